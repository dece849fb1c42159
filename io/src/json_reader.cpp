#include "silosense/io/json_reader.h"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "silosense/io/errors.h"

namespace silosense::io {
namespace {

// "an array", "a string", ... for messages.
std::string type_phrase(const nlohmann::json& v) {
  switch (v.type()) {
    case nlohmann::json::value_t::null:
      return "null";
    case nlohmann::json::value_t::object:
      return "an object";
    case nlohmann::json::value_t::array:
      return "an array";
    case nlohmann::json::value_t::string:
      return "a string";
    case nlohmann::json::value_t::boolean:
      return "a boolean";
    case nlohmann::json::value_t::binary:
      return "binary data";
    case nlohmann::json::value_t::discarded:
      return "discarded";
    default:
      return "a number";
  }
}

std::string too_large(const std::string& where, std::uintmax_t bytes) {
  return fmt::format(
      "{}: {} bytes, more than the {} MiB silosense reads from a JSON file; is it the right "
      "file?",
      where, bytes, kMaxJsonBytes >> 20);
}

}  // namespace

nlohmann::json parse_json(const std::string& text, const std::string& where) {
  if (text.size() > kMaxJsonBytes) throw InputError(too_large(where, text.size()));
  // The parser itself keeps its own stack; the callback stops a document that nests too deep
  // before the tree is built (depth counts the containers around the one being opened).
  const auto limit_depth = [&where](int depth, nlohmann::json::parse_event_t event,
                                    nlohmann::json&) {
    if ((event == nlohmann::json::parse_event_t::object_start ||
         event == nlohmann::json::parse_event_t::array_start) &&
        depth >= kMaxJsonDepth) {
      throw InputError(
          fmt::format("{}: not valid JSON: arrays and objects nest deeper than {} levels", where,
                      kMaxJsonDepth));
    }
    return true;
  };
  try {
    return nlohmann::json::parse(text, limit_depth);
  } catch (const nlohmann::json::parse_error& e) {
    // what() is "[json.exception.parse_error.101] parse error at line L, column C: ..."
    std::string what = e.what();
    if (const auto close = what.find("] ");
        what.rfind("[json.exception.", 0) == 0 && close != std::string::npos)
      what.erase(0, close + 2);
    throw InputError(fmt::format("{}: not valid JSON: {} (byte {})", where, what, e.byte));
  } catch (const nlohmann::json::out_of_range& e) {
    // A number beyond a double, such as 1e999: "number overflow parsing '1e999'".
    // nlohmann says which text, not where: the first occurrence of that text gives the line.
    std::string what = e.what();
    if (const auto close = what.find("] "); close != std::string::npos) what.erase(0, close + 2);
    std::string at;
    const auto q1 = what.find('\''), q2 = what.rfind('\'');
    if (q1 != std::string::npos && q2 > q1 + 1) {
      const auto pos = text.find(what.substr(q1 + 1, q2 - q1 - 1));
      if (pos != std::string::npos)
        at = fmt::format(
            " at line {}",
            1 + std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(pos), '\n'));
    }
    throw InputError(fmt::format(
        "{}: not valid JSON: {}{}; give a finite number (at most about 1.8e308)", where, what, at));
  }
}

std::string read_json_text(const std::string& path, const std::string& what) {
  std::error_code ec;
  const std::uintmax_t bytes = std::filesystem::file_size(path, ec);
  if (!ec && bytes > kMaxJsonBytes) throw InputError(too_large(path, bytes));
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(fmt::format("{}: cannot open {}", path, what));
  std::stringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

nlohmann::json read_json_file(const std::string& path, const std::string& what) {
  return parse_json(read_json_text(path, what), path);
}

JsonNode::JsonNode(const nlohmann::json& value, std::string where,
                   nlohmann::json::json_pointer pointer)
    : value_(&value), where_(std::move(where)), pointer_(std::move(pointer)) {}

std::string JsonNode::pointer() const {
  return pointer_.empty() ? std::string("(the document)") : pointer_.to_string();
}

void JsonNode::fail(std::string_view problem) const {
  throw InputError(fmt::format("{}: {}: {}", where_, pointer(), problem));
}

void JsonNode::wrong_type(std::string_view expected) const {
  fail(fmt::format("is {}; expected {}", type_phrase(*value_), expected));
}

const JsonNode& JsonNode::expect_object() const {
  if (!value_->is_object()) wrong_type("an object");
  return *this;
}

const JsonNode& JsonNode::expect_array() const {
  if (!value_->is_array()) wrong_type("an array");
  return *this;
}

std::optional<JsonNode> JsonNode::find(const std::string& key) const {
  expect_object();
  const auto it = value_->find(key);
  if (it == value_->end()) return std::nullopt;
  return JsonNode(*it, where_, pointer_ / key);
}

bool JsonNode::contains(const std::string& key) const { return find(key).has_value(); }

JsonNode JsonNode::at(const std::string& key, std::string_view expected) const {
  std::optional<JsonNode> member = find(key);
  if (!member) {
    throw InputError(fmt::format("{}: {}: key is missing{}{}", where_, (pointer_ / key).to_string(),
                                 expected.empty() ? "" : "; expected ", expected));
  }
  return *member;
}

JsonNode JsonNode::at(std::size_t index) const {
  if (index >= size()) fail(fmt::format("has {} elements, no element {}", size(), index));
  return JsonNode((*value_)[index], where_, pointer_ / index);
}

std::size_t JsonNode::size() const { return expect_array().value_->size(); }

double JsonNode::number() const {
  if (!value_->is_number()) wrong_type("a number");
  const double v = value_->get<double>();
  if (!std::isfinite(v)) fail(fmt::format("{} is not a finite number; give a finite number", v));
  return v;
}

double JsonNode::number(double min, double max) const {
  const double v = number();
  if (!(v >= min && v <= max))
    fail(fmt::format("is {}; expected a number in [{:g}, {:g}]", value_->dump(), min, max));
  return v;
}

std::int64_t JsonNode::integer(std::int64_t min, std::int64_t max) const {
  const double v = number();
  if (v != std::floor(v) || !(v >= static_cast<double>(min) && v <= static_cast<double>(max)))
    fail(fmt::format("is {}; expected an integer in [{}, {}]", value_->dump(), min, max));
  if (value_->is_number_integer()) {
    // Exact for integers beyond 2^53, which a double rounds.
    const std::int64_t i = value_->is_number_unsigned()
                               ? static_cast<std::int64_t>(std::min<std::uint64_t>(
                                     value_->get<std::uint64_t>(), std::uint64_t(INT64_MAX)))
                               : value_->get<std::int64_t>();
    if (i < min || i > max)
      fail(fmt::format("is {}; expected an integer in [{}, {}]", value_->dump(), min, max));
    return i;
  }
  return static_cast<std::int64_t>(v);
}

std::string JsonNode::string() const {
  if (!value_->is_string()) wrong_type("a string");
  return value_->get<std::string>();
}

bool JsonNode::boolean() const {
  if (!value_->is_boolean()) wrong_type("true or false");
  return value_->get<bool>();
}

}  // namespace silosense::io
