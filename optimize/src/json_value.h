#pragma once
// A small JSON reader for the layout files silosense writes (layouts.json): enough of RFC 8259
// for our own output and hand edits of it. Errors carry the byte offset's line and column.
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <variant>
#include <vector>

namespace silosense::optimize::detail {

struct JsonValue;
using JsonArray = std::vector<JsonValue>;
using JsonObject = std::map<std::string, JsonValue>;

struct JsonValue {
  std::variant<std::nullptr_t, bool, double, std::string, std::shared_ptr<JsonArray>,
               std::shared_ptr<JsonObject>>
      value;

  bool is_number() const { return std::holds_alternative<double>(value); }
  bool is_string() const { return std::holds_alternative<std::string>(value); }
  bool is_array() const { return std::holds_alternative<std::shared_ptr<JsonArray>>(value); }
  bool is_object() const { return std::holds_alternative<std::shared_ptr<JsonObject>>(value); }
  double number() const { return std::get<double>(value); }
  const std::string& string() const { return std::get<std::string>(value); }
  const JsonArray& array() const { return *std::get<std::shared_ptr<JsonArray>>(value); }
  const JsonObject& object() const { return *std::get<std::shared_ptr<JsonObject>>(value); }
  // Member `key` of an object, or nullptr when absent (or when this is not an object).
  const JsonValue* find(const std::string& key) const;
};

struct JsonError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Throws JsonError("line L, column C: ...").
JsonValue parse_json(const std::string& text);
// A JSON string literal for `s`, quotes included.
std::string json_quote(const std::string& s);

}  // namespace silosense::optimize::detail
