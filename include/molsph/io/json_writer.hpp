// A minimal JSON writer: objects with keys in insertion order (summary.json) and arrays of them
// (`molsph list --json`), numbers with 17 significant digits (round-trip exact) or, by
// add_shortest, as their shortest round-trip text, non-finite numbers as null.
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace molsph {

/// Length of the valid UTF-8 sequence starting at s[k] (1-4), or 0 if there is none.
std::size_t utf8_sequence_length(const std::string& s, std::size_t k);

class JsonArray;

class JsonObject {
 public:
  JsonObject& add(const std::string& key, const std::string& value);
  JsonObject& add(const std::string& key, const char* value) { return add(key, std::string(value)); }
  JsonObject& add(const std::string& key, double value);
  JsonObject& add(const std::string& key, long value);
  JsonObject& add(const std::string& key, int value) { return add(key, static_cast<long>(value)); }
  JsonObject& add(const std::string& key, bool value);
  /// A number as its shortest text that reads back as the same double (0.01, not
  /// 0.010000000000000000208): for values a person typed, like a parameter's default.
  JsonObject& add_shortest(const std::string& key, double value);
  JsonObject& add_null(const std::string& key);
  /// Adds a nested object, already rendered.
  JsonObject& add_object(const std::string& key, const JsonObject& value);
  JsonObject& add_array(const std::string& key, const JsonArray& value);
  [[nodiscard]] std::string str(int indent = 0) const;

  /// A JSON (and TOML basic) string literal: quotes, backslashes and control characters
  /// escaped, and every byte that is not part of valid UTF-8 (a path like $'\xff') written as
  /// U+FFFD, so the file is valid UTF-8 JSON whatever the text.
  static std::string quote(const std::string& s);

 private:
  // key, value rendered at indent 0 (str() indents nested values to their depth)
  std::vector<std::pair<std::string, std::string>> items_;
};

class JsonArray {
 public:
  JsonArray& push(const std::string& value);
  JsonArray& push_shortest(double value);
  JsonArray& push(const JsonObject& value);
  [[nodiscard]] bool empty() const { return items_.empty(); }
  /// "[]" when empty, else one element a line.
  [[nodiscard]] std::string str(int indent = 0) const;

 private:
  std::vector<std::string> items_;  // rendered at indent 0
};

}  // namespace molsph
