#include "silosense/io/json_reader.h"

#include <fmt/core.h>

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

}  // namespace

nlohmann::json parse_json(const std::string& text, const std::string& where) {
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
  }
}

nlohmann::json read_json_file(const std::string& path, const std::string& what) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(fmt::format("{}: cannot open {}", path, what));
  std::stringstream buffer;
  buffer << in.rdbuf();
  return parse_json(buffer.str(), path);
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
  return value_->get<double>();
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
