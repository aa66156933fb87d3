#include "molsph/io/json_writer.hpp"

#include <cmath>

#include <fmt/format.h>

namespace molsph {
namespace {

/// A value rendered at indent 0, moved to `indent`: every line after its first gains that many
/// spaces. Only structure has raw newlines (quote() escapes them in strings), so this is exact.
std::string indented(const std::string& rendered, int indent) {
  std::string out;
  out.reserve(rendered.size());
  for (const char c : rendered) {
    out += c;
    if (c == '\n') out.append(static_cast<std::size_t>(indent), ' ');
  }
  return out;
}

std::string shortest(double value) {
  return std::isfinite(value) ? fmt::format("{}", value) : std::string("null");
}

}  // namespace

std::size_t utf8_sequence_length(const std::string& s, std::size_t k) {
  const auto b = [&](std::size_t i) { return static_cast<unsigned char>(s[i]); };
  const unsigned char c = b(k);
  const std::size_t n = c < 0x80 ? 1 : (c >> 5) == 0x6 ? 2 : (c >> 4) == 0xe ? 3 : (c >> 3) == 0x1e ? 4 : 0;
  if (n == 0 || k + n > s.size()) return 0;
  for (std::size_t i = 1; i < n; ++i)
    if ((b(k + i) >> 6) != 0x2) return 0;
  if (n == 2 && c < 0xc2) return 0;                      // overlong
  if (n == 3 && c == 0xe0 && b(k + 1) < 0xa0) return 0;  // overlong
  if (n == 3 && c == 0xed && b(k + 1) >= 0xa0) return 0;  // UTF-16 surrogates
  if (n == 4 && (c > 0xf4 || (c == 0xf0 && b(k + 1) < 0x90) || (c == 0xf4 && b(k + 1) >= 0x90))) return 0;
  return n;
}

std::string JsonObject::quote(const std::string& s) {
  std::string out = "\"";
  for (std::size_t k = 0; k < s.size(); ++k) {
    const char c = s[k];
    if (static_cast<unsigned char>(c) >= 0x80) {
      const std::size_t n = utf8_sequence_length(s, k);
      if (n == 0) {
        out += "\\ufffd";
      } else {
        out.append(s, k, n);
        k += n - 1;
      }
      continue;
    }
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\t': out += "\\t"; break;
      case '\r': out += "\\r"; break;
      default:
        if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) out += fmt::format("\\u{:04x}", static_cast<int>(c));
        else out += c;
    }
  }
  return out + "\"";
}

JsonObject& JsonObject::add(const std::string& key, const std::string& value) {
  items_.emplace_back(key, quote(value));
  return *this;
}
JsonObject& JsonObject::add(const std::string& key, double value) {
  items_.emplace_back(key, std::isfinite(value) ? fmt::format("{:.17g}", value) : std::string("null"));
  return *this;
}
JsonObject& JsonObject::add(const std::string& key, long value) {
  items_.emplace_back(key, fmt::format("{}", value));
  return *this;
}
JsonObject& JsonObject::add(const std::string& key, bool value) {
  items_.emplace_back(key, value ? "true" : "false");
  return *this;
}
JsonObject& JsonObject::add_shortest(const std::string& key, double value) {
  items_.emplace_back(key, shortest(value));
  return *this;
}
JsonObject& JsonObject::add_null(const std::string& key) {
  items_.emplace_back(key, "null");
  return *this;
}
JsonObject& JsonObject::add_object(const std::string& key, const JsonObject& value) {
  items_.emplace_back(key, value.str());
  return *this;
}
JsonObject& JsonObject::add_array(const std::string& key, const JsonArray& value) {
  items_.emplace_back(key, value.str());
  return *this;
}

std::string JsonObject::str(int indent) const {
  const std::string pad(static_cast<std::size_t>(indent) + 2, ' ');
  std::string out = "{\n";
  for (std::size_t k = 0; k < items_.size(); ++k) {
    out += pad + quote(items_[k].first) + ": " + indented(items_[k].second, indent + 2);
    out += k + 1 < items_.size() ? ",\n" : "\n";
  }
  return out + std::string(static_cast<std::size_t>(indent), ' ') + "}";
}

JsonArray& JsonArray::push(const std::string& value) {
  items_.push_back(JsonObject::quote(value));
  return *this;
}
JsonArray& JsonArray::push_shortest(double value) {
  items_.push_back(shortest(value));
  return *this;
}
JsonArray& JsonArray::push(const JsonObject& value) {
  items_.push_back(value.str());
  return *this;
}

std::string JsonArray::str(int indent) const {
  if (items_.empty()) return "[]";
  const std::string pad(static_cast<std::size_t>(indent) + 2, ' ');
  std::string out = "[\n";
  for (std::size_t k = 0; k < items_.size(); ++k) {
    out += pad + indented(items_[k], indent + 2);
    out += k + 1 < items_.size() ? ",\n" : "\n";
  }
  return out + std::string(static_cast<std::size_t>(indent), ' ') + "]";
}

}  // namespace molsph
