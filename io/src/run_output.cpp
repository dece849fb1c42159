#include "silosense/io/run_output.h"

#include <fcntl.h>
#include <fmt/core.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>

#include "silosense/io/errors.h"
#include "silosense/io/snapshot_file.h"
#include "xdmf_writer.h"

namespace silosense::io {

namespace fs = std::filesystem;

namespace {
std::string holder_of(int fd) {
  char buf[512] = {};
  const ssize_t n = ::pread(fd, buf, sizeof buf - 1, 0);
  std::string s = n > 0 ? std::string(buf, static_cast<std::size_t>(n)) : std::string();
  while (!s.empty() && (s.back() == '\n' || s.back() == '\0')) s.pop_back();
  return s.empty() ? std::string("its pid is not recorded") : s;
}
}  // namespace

OutputLock::OutputLock(const std::string& path, const std::string& option, const std::string& what)
    : lock_path_(path + ".lock") {
  // The holder removes the lock file when it is done, so a lock taken on a file that was just
  // unlinked is retried on the new one (the path must still name the locked file).
  for (int attempt = 0; attempt < 50; ++attempt) {
    const int fd = ::open(lock_path_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd < 0)
      throw InputError(fmt::format(
          "{} {}: cannot create its lock file {}: {}; check that the folder exists and is "
          "writable",
          option, path, lock_path_, std::strerror(errno)));
    if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
      const std::string other = holder_of(fd);
      ::close(fd);
      throw InputError(fmt::format(
          "{} {}: another silosense is writing it ({}); wait for it to finish, or write the "
          "output elsewhere",
          option, path, other));
    }
    struct stat held {
    }, named{};
    if (::fstat(fd, &held) == 0 && ::stat(lock_path_.c_str(), &named) == 0 &&
        held.st_ino == named.st_ino && held.st_dev == named.st_dev) {
      fd_ = fd;
      break;
    }
    ::close(fd);
  }
  if (fd_ < 0)
    throw RuntimeFailure(fmt::format("{}: cannot take the output's lock {}", path, lock_path_));
  const std::string me = fmt::format("pid {}: {}\n", ::getpid(), what);
  if (::ftruncate(fd_, 0) != 0 || ::pwrite(fd_, me.data(), me.size(), 0) < 0) {
    // The lock holds without the note; a refused writer then says the pid is not recorded.
  }
}

OutputLock::~OutputLock() {
  if (fd_ < 0) return;
  ::unlink(lock_path_.c_str());
  ::close(fd_);
}

std::string part_path_for(const std::string& path) {
  return fs::path(path).has_extension() ? path + ".part" : path + ".h5.part";
}

std::string failed_path_for(const std::string& path) {
  fs::path p(path);
  const std::string ext = p.has_extension() ? p.extension().string() : std::string(".h5");
  p.replace_extension();
  return p.string() + ".failed" + ext;
}

void publish_run_file(const std::string& part, const std::string& path) {
  std::error_code ec;
  fs::rename(part, path, ec);
  if (ec)
    throw RuntimeFailure(fmt::format("{}: cannot move the finished run {} into place: {}", path,
                                     part, ec.message()));
  const SnapshotReader done(path);
  std::vector<XdmfFrame> frames;
  for (const auto& m : done.frames())
    frames.push_back({m.name, m.time_s, m.particle_count, m.stage});
  write_xdmf(xdmf_path_for(path), path, frames, done.info().silo);
  fs::remove(xdmf_path_for(part), ec);
}

void remove_run_file(const std::string& part) {
  std::error_code ec;
  fs::remove(part, ec);
  fs::remove(xdmf_path_for(part), ec);
}

}  // namespace silosense::io
