#include "silosense/io/errors.h"

namespace silosense::io {
namespace {
std::string join_lines(const std::vector<std::string>& lines) {
  std::string out;
  for (const auto& l : lines) {
    if (!out.empty()) out += '\n';
    out += l;
  }
  return out;
}
}  // namespace

InputError::InputError(std::string message)
    : std::runtime_error(message), problems_{std::move(message)} {}

InputError::InputError(std::vector<std::string> problems)
    : std::runtime_error(join_lines(problems)), problems_(std::move(problems)) {}

void Problems::append(const Problems& other) {
  lines_.insert(lines_.end(), other.lines_.begin(), other.lines_.end());
}

void Problems::throw_if_any() const {
  if (!lines_.empty()) throw InputError(lines_);
}

}  // namespace silosense::io
