#include "simulate_output.h"

#include <fmt/core.h>

#include <filesystem>

#include "silosense/io/errors.h"
#include "silosense/io/run_output.h"

namespace silosense::app {

void fail_run(const std::string& why, const std::string& part, const std::string& output,
              const std::string& checkpoint) {
  namespace fs = std::filesystem;
  std::string note;
  if (!checkpoint.empty() && fs::exists(checkpoint)) {
    note = fmt::format(
        "; {} is unchanged; the run so far is in {} with its checkpoint {}: fix the cause and "
        "`silosense simulate --resume {}`, or run afresh",
        output, part, checkpoint, checkpoint);
  } else {
    const std::string failed = io::failed_path_for(output);
    try {
      io::publish_run_file(part, failed);
      note = fmt::format("; {} is unchanged; the frames written before the failure are in {}",
                         output, failed);
    } catch (const std::exception&) {
      io::remove_run_file(part);
      note = fmt::format("; {} is unchanged", output);
    }
  }
  throw io::RuntimeFailure(why + note);
}

void remove_checkpoint(const std::string& path) {
  std::error_code ec;
  std::filesystem::remove(path, ec);
  std::filesystem::remove(path + ".tmp", ec);
}

}  // namespace silosense::app
