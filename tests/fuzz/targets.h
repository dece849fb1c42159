#pragma once
// The readers the fuzz driver feeds: per target its seed corpus (the project's own valid
// inputs, built in-process through our writers), its regression inputs, and the call of the
// reader through the library's public API.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "mutator.h"

namespace silosense::fuzz {

enum class Outcome { kAccepted, kInputError, kRuntimeFailure };

struct Context {
  std::string scratch;  // a folder of this process's own for temporary files
  std::string source_dir;
};

// A reader's run on one input; throws what the reader throws. `variant` is drawn per case
// (which files, which options) so that the case stays reproducible.
using ReaderCall = std::function<Outcome(const std::string& bytes, std::uint64_t variant,
                                         const Context& context, std::string* name_in_messages)>;

struct Regression {
  std::string name;
  std::string bytes;
};

struct Target {
  std::string name;
  std::string extension;  // of saved inputs: ".toml", ".json", ".h5", ...
  InputKind kind = InputKind::kText;
  std::function<std::vector<std::string>(const Context&)> corpus;
  // Generated regression inputs too large to keep as files (deep nesting).
  std::function<std::vector<Regression>()> generated_regressions;
  ReaderCall run;
};

const std::vector<Target>& all_targets();
const Target* find_target(const std::string& name);

// Writes `bytes` to `path` whole; throws std::runtime_error when it cannot.
void write_bytes(const std::string& path, const std::string& bytes);
std::string read_bytes(const std::string& path);

}  // namespace silosense::fuzz
