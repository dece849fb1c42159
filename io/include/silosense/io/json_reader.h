#pragma once
// Reading and writing JSON through nlohmann::json, with errors people can act on. A syntax error
// names the file, the line, the column and the byte; a missing or mistyped member names the file,
// its JSON pointer (RFC 6901, e.g. /layouts/0/sensors/1/theta_deg) and what was expected. All
// throw InputError (exit code 2).
#include <cstddef>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>

namespace silosense::io {

// Deeper nesting than this is refused before it is built: our files nest a few levels, and a
// hostile file must not exhaust the stack of whoever walks the tree.
inline constexpr int kMaxJsonDepth = 256;
// Larger documents are refused before they are parsed: the tree takes several times the text's
// size, and our largest (layouts.json with every snapshot's error, --per-snapshot, of a large
// ensemble) stay well below this.
inline constexpr std::size_t kMaxJsonBytes = std::size_t{256} << 20;

// Parses `text`, read from `where` (a file name, for messages); text longer than kMaxJsonBytes or
// nested deeper than kMaxJsonDepth is an InputError.
nlohmann::json parse_json(const std::string& text, const std::string& where);
// The text of the file at `path`, refused (InputError) when it cannot be opened or is larger than
// kMaxJsonBytes; `what` names it in the messages ("the layouts file").
std::string read_json_text(const std::string& path, const std::string& what);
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
  double number_at(const std::string& key, double min, double max) const {
    return at(key, "a number").number(min, max);
  }
  std::int64_t integer_at(const std::string& key, std::int64_t min, std::int64_t max) const {
    return at(key, "an integer").integer(min, max);
  }
  std::string string_at(const std::string& key) const { return at(key, "a string").string(); }
  // Member `key` when present (this must be an object).
  std::optional<JsonNode> find(const std::string& key) const;
  bool contains(const std::string& key) const;
  // Element `index` of this array.
  JsonNode at(std::size_t index) const;
  // Elements of this array (throws when it is not one).
  std::size_t size() const;

  // A finite number (a JSON number too large for a double, such as 1e999, is refused).
  double number() const;
  // A finite number in [min, max]; the error names the range.
  double number(double min, double max) const;
  // A whole number in [min, max] (12 or 12.0); the error names the range.
  std::int64_t integer(std::int64_t min, std::int64_t max) const;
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
