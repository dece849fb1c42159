#pragma once
// What `simulate` does with its run file when a run fails (shared by silo and generic runs).
#include <string>

namespace silosense::app {

// A run that failed after its temporary run file `part` was started: the previous `output`
// stays. With a checkpoint on disk the temporary run file stays beside it (a failure from a full
// disk can be resumed once there is room); otherwise its frames move to RUN.failed.h5 for the
// diagnosis. Throws io::RuntimeFailure with `why` and where the files are.
[[noreturn]] void fail_run(const std::string& why, const std::string& part,
                           const std::string& output, const std::string& checkpoint);

// Removes a checkpoint and its temporary file, ignoring errors.
void remove_checkpoint(const std::string& path);

}  // namespace silosense::app
