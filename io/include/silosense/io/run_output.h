#pragma once
// A run's output written safely: the run file is built as PATH.part beside PATH (with its live
// XDMF sidecar) and renamed over PATH only when the run has finished, so a crash or a failed run
// never leaves half a file where a good one was; a lock (PATH.lock, flock) held for the whole run
// refuses a second silosense writing the same PATH before it touches any file. HDF5 takes its own
// flock on the files it opens, so the lock is a file of its own.
#include <string>

namespace silosense::io {

class OutputLock {
 public:
  // Takes PATH.lock without waiting. InputError "<option> PATH: another silosense is writing it
  // (pid N: <its what>); ..." when another process holds it, or when the lock cannot be created
  // (the folder is missing or not writable). `what` describes this writer for such a message.
  OutputLock(const std::string& path, const std::string& option, const std::string& what);
  // Releases the lock and removes the lock file.
  ~OutputLock();
  OutputLock(const OutputLock&) = delete;
  OutputLock& operator=(const OutputLock&) = delete;

 private:
  std::string lock_path_;
  int fd_ = -1;
};

// The temporary run file for PATH: PATH.part (RUN.h5 -> RUN.h5.part, whose sidecar the writer
// names RUN.h5.xmf); an output without an extension gets PATH.h5.part, so the two sidecars differ.
std::string part_path_for(const std::string& path);
// Where a failed run's frames are kept: RUN.h5 -> RUN.failed.h5.
std::string failed_path_for(const std::string& path);

// Moves a finished run file into place: renames `part` over `path`, writes the sidecar of `path`
// (RUN.xmf, naming RUN.h5) and removes the part's. RuntimeFailure when the rename fails.
void publish_run_file(const std::string& part, const std::string& path);

// Removes a temporary run file and its sidecar, ignoring errors.
void remove_run_file(const std::string& part);

}  // namespace silosense::io
