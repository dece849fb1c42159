#pragma once
// Reading and writing JSON through nlohmann::json, with errors people can act on. A syntax error
// names the file, the line, the column and the byte; a missing or mistyped member names the file,
// its JSON pointer (RFC 6901, e.g. /layouts/0/sensors/1/theta_deg) and what was expected. All
// throw InputError (exit code 2).
#include <cstddef>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>

namespace silosense::io {

// Deeper nesting than this is refused before it is built: our files nest a few levels, and a
// hostile file must not exhaust the stack of whoever walks the tree.
inline constexpr int kMaxJsonDepth = 256;

// Parses `text`, read from `where` (a file name, for messages).
nlohmann::json parse_json(const std::string& text, const std::string& where);
// Reads and parses the file at `path`; `what` names it in the open error ("the layouts file").
nlohmann::json read_json_file(const std::string& path, const std::string& what);

// The text of a document as silosense writes it: two-space indent, a final newline. Invalid
// UTF-8 in a string is replaced by U+FFFD; NaN and infinity are written as null.
template <class Json>
std::string json_text(const Json& doc) {
  return doc.dump(2, ' ', false, Json::error_handler_t::replace) + "\n";
}

// A value inside a parsed document that knows where it is, so that every access can name the
// file and the JSON pointer when the value is missing or of the wrong type.
class JsonNode {
 public:
  JsonNode(const nlohmann::json& value, std::string where,
           nlohmann::json::json_pointer pointer = nlohmann::json::json_pointer());

  const nlohmann::json& json() const { return *value_; }
  const std::string& where() const { return where_; }
  // "/layouts/0", or "(the document)" for the root.
  std::string pointer() const;

  // Member `key` of this object; throws when this is not an object or the key is absent
  // (`expected`, e.g. "a number", completes that message).
  JsonNode at(const std::string& key, std::string_view expected = {}) const;
  double number_at(const std::string& key) const { return at(key, "a number").number(); }
  std::string string_at(const std::string& key) const { return at(key, "a string").string(); }
  // Member `key` when present (this must be an object).
  std::optional<JsonNode> find(const std::string& key) const;
  bool contains(const std::string& key) const;
  // Element `index` of this array.
  JsonNode at(std::size_t index) const;
  // Elements of this array (throws when it is not one).
  std::size_t size() const;

  double number() const;
  std::string string() const;
  bool boolean() const;
  // Throws unless this is an object / an array.
  const JsonNode& expect_object() const;
  const JsonNode& expect_array() const;

  // Throws InputError "<where>: <pointer>: <problem>".
  [[noreturn]] void fail(std::string_view problem) const;

 private:
  [[noreturn]] void wrong_type(std::string_view expected) const;

  const nlohmann::json* value_;
  std::string where_;
  nlohmann::json::json_pointer pointer_;
};

}  // namespace silosense::io
