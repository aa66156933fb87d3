// A minimal writer for flat JSON objects (summary.json): keys in insertion order, numbers with
// 17 significant digits (round-trip exact), non-finite numbers as null.
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace molsph {

/// Length of the valid UTF-8 sequence starting at s[k] (1-4), or 0 if there is none.
std::size_t utf8_sequence_length(const std::string& s, std::size_t k);

class JsonObject {
 public:
  JsonObject& add(const std::string& key, const std::string& value);
  JsonObject& add(const std::string& key, const char* value) { return add(key, std::string(value)); }
  JsonObject& add(const std::string& key, double value);
  JsonObject& add(const std::string& key, long value);
  JsonObject& add(const std::string& key, int value) { return add(key, static_cast<long>(value)); }
  JsonObject& add(const std::string& key, bool value);
  /// Adds a nested object, already rendered.
  JsonObject& add_object(const std::string& key, const JsonObject& value);
  [[nodiscard]] std::string str(int indent = 0) const;

  /// A JSON (and TOML basic) string literal: quotes, backslashes and control characters
  /// escaped, and every byte that is not part of valid UTF-8 (a path like $'\xff') written as
  /// U+FFFD, so the file is valid UTF-8 JSON whatever the text.
  static std::string quote(const std::string& s);

 private:
  std::vector<std::pair<std::string, std::string>> items_;  // key, rendered value
};

}  // namespace molsph
