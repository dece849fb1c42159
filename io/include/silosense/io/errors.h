#pragma once
// The few error kinds of silosense (see docs/ARCHITECTURE.md):
//  - InputError: the user's input is wrong (exit code 2). Carries every problem found, each a
//    full line naming the file, the key or line, and the fix.
//  - RuntimeFailure: the run itself failed (numerical blow-up, I/O failure; exit code 1).
// Invariant violations in our own code are asserts, not exceptions.
#include <stdexcept>
#include <string>
#include <vector>

namespace silosense::io {

class InputError : public std::runtime_error {
 public:
  explicit InputError(std::string message);
  explicit InputError(std::vector<std::string> problems);
  const std::vector<std::string>& problems() const { return problems_; }

 private:
  std::vector<std::string> problems_;
};

class RuntimeFailure : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Collects problems so that all of them are reported together; throws once at the end.
class Problems {
 public:
  void add(std::string line) { lines_.push_back(std::move(line)); }
  bool empty() const { return lines_.empty(); }
  std::size_t size() const { return lines_.size(); }
  const std::vector<std::string>& lines() const { return lines_; }
  void append(const Problems& other);
  // Throws InputError with every collected problem when there is any.
  void throw_if_any() const;

 private:
  std::vector<std::string> lines_;
};

}  // namespace silosense::io
