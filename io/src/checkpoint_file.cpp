#include "silosense/io/checkpoint_file.h"

#include <fcntl.h>
#include <fmt/core.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include "h5_util.h"
#include "silosense/io/errors.h"
#include "silosense/io/version.h"

namespace silosense::io {

namespace {
// What to do with a checkpoint this build cannot continue from.
std::string writer_fix(const std::string& tool_version) {
  return fmt::format(
      "re-run the scenario without --resume, or resume with the silosense that "
      "wrote it ({})",
      tool_version.empty() ? "its version is not recorded" : tool_version);
}

template <class T>
const T& entry(const std::map<std::string, T>& m, const std::string& key, const Checkpoint& c,
               const char* kind) {
  const auto it = m.find(key);
  if (it == m.end())
    throw InputError(
        fmt::format("{}: checkpoint entry \"{}\" ({}) is missing, so the file is "
                    "not a checkpoint of this kind of run or was written by another "
                    "silosense; {}",
                    c.source, key, kind, writer_fix(c.tool_version)));
  return it->second;
}

template <class V>
const V& sized(const V& v, const std::string& key, std::optional<std::size_t> size,
               const std::string& file) {
  if (size && v.size() != *size)
    throw InputError(
        fmt::format("{}: checkpoint entry \"{}\" has {} values where {} belong; the "
                    "file is damaged",
                    file, key, v.size(), *size));
  return v;
}

void check_key(const std::string& key) {
  if (key.empty() || key.find('/') != std::string::npos)
    throw RuntimeFailure(
        fmt::format("internal: checkpoint key \"{}\" must be non-empty without '/'", key));
}

// Data reaches the disk before the rename makes it the checkpoint.
void sync_file(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY);
  if (fd < 0 || ::fsync(fd) != 0) {
    const std::string why = std::strerror(errno);
    if (fd >= 0) ::close(fd);
    throw RuntimeFailure(fmt::format("{}: cannot sync the checkpoint to disk: {}", path, why));
  }
  ::close(fd);
}
}  // namespace

const std::vector<double>& Checkpoint::reals_of(const std::string& key,
                                                std::optional<std::size_t> size) const {
  return sized(entry(reals, key, *this, "numbers"), key, size, source);
}
const std::vector<std::int64_t>& Checkpoint::ints_of(const std::string& key,
                                                     std::optional<std::size_t> size) const {
  return sized(entry(ints, key, *this, "integers"), key, size, source);
}
const std::string& Checkpoint::text(const std::string& key) const {
  return entry(texts, key, *this, "text");
}

void write_checkpoint(const std::string& path, const Checkpoint& c) {
  h5::silence_errors();
  const std::string tmp = path + ".tmp";
  {
    h5::Handle file(H5Fcreate(tmp.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT));
    if (!file.valid())
      throw RuntimeFailure(fmt::format(
          "{}: cannot create the checkpoint; check that the folder exists and is writable", tmp));
    const hid_t f = file.get();
    h5::write_attr(f, "format", std::string(kCheckpointFormat));
    h5::write_attr(f, "version", static_cast<std::int64_t>(kCheckpointVersion));
    h5::write_attr(f, "tool_version", version_string());
    auto reals = h5::create_group(f, "reals");
    for (const auto& [key, v] : c.reals) {
      check_key(key);
      h5::write_doubles(reals.get(), key, v.data(), v.size(), 0);
    }
    auto ints = h5::create_group(f, "ints");
    for (const auto& [key, v] : c.ints) {
      check_key(key);
      h5::write_ints(ints.get(), key, v.data(), v.size());
    }
    auto texts = h5::create_group(f, "texts");
    for (const auto& [key, v] : c.texts) {
      check_key(key);
      h5::write_attr(texts.get(), key, v);
    }
    if (H5Fflush(f, H5F_SCOPE_GLOBAL) < 0)
      throw RuntimeFailure(tmp + ": writing the checkpoint failed (disk full?)");
  }
  sync_file(tmp);
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec)
    throw RuntimeFailure(
        fmt::format("{}: cannot rename the new checkpoint into place: {}", path, ec.message()));
}

Checkpoint read_checkpoint(const std::string& path) {
  h5::silence_errors();
  if (!std::filesystem::is_regular_file(path))
    throw InputError(fmt::format("{}: no such checkpoint file", path));
  h5::Handle file(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT));
  if (!file.valid())
    throw InputError(
        fmt::format("{}: not an HDF5 file (or damaged); give a checkpoint written "
                    "by `silosense simulate --checkpoint-every`",
                    path));
  const hid_t f = file.get();
  if (h5::read_attr_string(f, "format").value_or("") != kCheckpointFormat)
    throw InputError(fmt::format("{}: not a silosense checkpoint (format attribute is not \"{}\")",
                                 path, kCheckpointFormat));
  Checkpoint c;
  c.source = path;
  c.tool_version = h5::read_attr_string(f, "tool_version").value_or("");
  const auto version = h5::read_attr_int(f, "version");
  if (version != kCheckpointVersion)
    throw InputError(
        fmt::format("{}: checkpoint {}, but this build ({}) reads format version {}; {}", path,
                    version ? fmt::format("format version {}", *version)
                            : std::string("without a format version"),
                    version_string(), kCheckpointVersion, writer_fix(c.tool_version)));
  try {
    auto reals = h5::open_group(f, "reals");
    auto ints = h5::open_group(f, "ints");
    auto texts = h5::open_group(f, "texts");
    if (!reals.valid() || !ints.valid() || !texts.valid())
      throw InputError(fmt::format("{}: checkpoint groups are missing; the file is damaged", path));
    for (const auto& name : h5::member_names(reals.get()))
      c.reals[name] = h5::read_doubles(reals.get(), name);
    for (const auto& name : h5::member_names(ints.get()))
      c.ints[name] = h5::read_ints(ints.get(), name);
    for (const auto& name : h5::attr_names(texts.get()))
      c.texts[name] = h5::read_attr_string(texts.get(), name).value_or("");
  } catch (const RuntimeFailure& e) {
    throw InputError(fmt::format("{}: {}; the checkpoint is damaged", path, e.what()));
  }
  return c;
}

}  // namespace silosense::io
