#include "silosense/ensemble/member_commands.h"

#include <fmt/format.h>

#include <fstream>

namespace silosense::ensemble {

std::vector<std::string> simulate_args(const std::string& scenario, const std::string& run,
                                       double checkpoint_every_s) {
  return {"simulate",
          scenario,
          "-o",
          run,
          "--threads",
          "1",
          "--checkpoint-every",
          fmt::format("{}", checkpoint_every_s)};
}

std::vector<std::string> resume_args(const std::string& checkpoint, const std::string& run,
                                     double checkpoint_every_s) {
  return {"simulate",
          "--resume",
          checkpoint,
          "-o",
          run,
          "--threads",
          "1",
          "--checkpoint-every",
          fmt::format("{}", checkpoint_every_s)};
}

std::vector<std::string> volume_args(const std::string& run, const std::string& surface) {
  return {"volume", run, "-o", surface};
}

std::string checkpoint_of(const std::string& run) { return run + ".ckpt"; }

std::string last_error_in_log(const std::string& log) {
  std::ifstream is(log);
  std::string line, found;
  while (std::getline(is, line))
    if (line.rfind("error:", 0) == 0 || line.rfind("failure:", 0) == 0) found = line;
  return found;
}

}  // namespace silosense::ensemble
