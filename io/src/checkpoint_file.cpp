#include "silosense/io/checkpoint_file.h"

#include <fcntl.h>
#include <fmt/core.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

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

constexpr const char kHdf5Signature[] = "\x89HDF\r\n\x1a\n";
constexpr std::size_t kSignatureBytes = 8;
const std::string kMagic = std::string(kCheckpointFormat) + "\n";

bool signature_at(const std::string& bytes, std::size_t at) {
  return bytes.size() >= at + kSignatureBytes &&
         bytes.compare(at, kSignatureBytes, kHdf5Signature, kSignatureBytes) == 0;
}

// The header's lines before its own hash line.
std::string header_body(std::int64_t version, std::size_t bytes, const std::string& checksum) {
  return fmt::format("{}version {}\nbytes {}\nchecksum fnv1a64 {}\n", kMagic, version, bytes,
                     checksum);
}

// Fills the user block of the finished HDF5 file at `path` with the header (the checksum of
// every byte after it), then syncs the file to disk so the rename publishes whole data.
void seal(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDWR);
  if (fd < 0)
    throw RuntimeFailure(
        fmt::format("{}: cannot reopen the checkpoint to seal it: {}", path, std::strerror(errno)));
  ContentHash hash;
  std::size_t size = kCheckpointHeaderBytes;
  std::vector<char> buf(1 << 20);
  bool ok = ::lseek(fd, static_cast<off_t>(kCheckpointHeaderBytes), SEEK_SET) >= 0;
  for (ssize_t n = 0; ok && (n = ::read(fd, buf.data(), buf.size())) != 0;) {
    if (n < 0) {
      ok = errno == EINTR;
      continue;
    }
    hash.add(buf.data(), static_cast<std::size_t>(n));
    size += static_cast<std::size_t>(n);
  }
  std::string header = header_body(kCheckpointVersion, size, hash.hex());
  header += fmt::format("header fnv1a64 {}\n", content_hash(header));
  header.resize(kCheckpointHeaderBytes, '\0');
  ok = ok && ::pwrite(fd, header.data(), header.size(), 0) == static_cast<ssize_t>(header.size());
  ok = ok && ::fsync(fd) == 0;
  const std::string why = std::strerror(errno);
  ::close(fd);
  if (!ok)
    throw RuntimeFailure(fmt::format(
        "{}: cannot write the checkpoint to disk: {} (disk full?); the previous checkpoint is kept",
        path, why));
}

void put_entries(hid_t f, const Checkpoint& c) {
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
}

// The HDF5 part, with room for the header in front (a user block HDF5 leaves alone).
void write_entries(const std::string& tmp, const Checkpoint& c) {
  const hid_t fcpl = H5Pcreate(H5P_FILE_CREATE);
  if (fcpl < 0 || H5Pset_userblock(fcpl, kCheckpointHeaderBytes) < 0) {
    if (fcpl >= 0) H5Pclose(fcpl);
    throw RuntimeFailure("internal: cannot set up the checkpoint's header block");
  }
  const hid_t f = H5Fcreate(tmp.c_str(), H5F_ACC_TRUNC, fcpl, H5P_DEFAULT);
  H5Pclose(fcpl);
  if (f < 0)
    throw RuntimeFailure(fmt::format(
        "{}: cannot create the checkpoint; check that the folder exists and is writable", tmp));
  bool ok = true;
  try {
    put_entries(f, c);
    ok = H5Fflush(f, H5F_SCOPE_GLOBAL) >= 0;
  } catch (...) {
    if (H5Fclose(f) < 0) h5::note_unclosed_file();
    throw;
  }
  // A failed close leaves HDF5 unable to shut down cleanly at exit (h5_util.h).
  if (H5Fclose(f) < 0) {
    h5::note_unclosed_file();
    ok = false;
  }
  if (!ok) throw RuntimeFailure(tmp + ": writing the checkpoint failed (disk full?)");
}

[[noreturn]] void damaged(const std::string& path, const std::string& what) {
  throw InputError(fmt::format(
      "{}: {}: the file is damaged; resume from an earlier checkpoint or run afresh (without "
      "--resume)",
      path, what));
}

std::string version_text(std::optional<std::int64_t> version) {
  return version ? fmt::format("format version {}", *version)
                 : std::string("without a format version");
}

[[noreturn]] void other_version(const std::string& path, std::optional<std::int64_t> version,
                                const std::string& tool_version) {
  throw InputError(fmt::format("{}: checkpoint {}, but this build ({}) reads format version {}; {}",
                               path, version_text(version), version_string(), kCheckpointVersion,
                               writer_fix(tool_version)));
}

// A file with no checkpoint header: an older checkpoint (HDF5 from byte 0), another HDF5 file,
// or not HDF5 at all.
[[noreturn]] void headerless(const std::string& path, const std::string& bytes) {
  const std::string fix =
      "give the checkpoint `silosense simulate --checkpoint-every` wrote (RUN.h5.ckpt)";
  if (!signature_at(bytes, 0))
    throw InputError(
        fmt::format("{}: not a silosense checkpoint (no checkpoint header); {}", path, fix));
  h5::Handle file(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT));
  const auto format =
      file.valid() ? h5::read_attr_string(file.get(), "format") : std::optional<std::string>{};
  if (format.value_or("") != kCheckpointFormat)
    throw InputError(fmt::format(
        "{}: not a silosense checkpoint: an HDF5 file of format \"{}\" (a run file?); {}", path,
        format.value_or("none"), fix));
  other_version(path, h5::read_attr_int(file.get(), "version"),
                h5::read_attr_string(file.get(), "tool_version").value_or(""));
}

// Checks the header against the bytes; returns nothing, throws InputError naming what differs.
void check_header(const std::string& path, const std::string& bytes) {
  if (bytes.empty()) damaged(path, "it is empty");
  const bool magic = bytes.compare(0, kMagic.size(), kMagic) == 0;
  if (!magic && !signature_at(bytes, kCheckpointHeaderBytes)) headerless(path, bytes);
  if (bytes.size() < kCheckpointHeaderBytes)
    damaged(path, fmt::format("truncated to {} bytes, shorter than its header", bytes.size()));
  const std::string header = bytes.substr(0, std::min(bytes.find('\0'), kCheckpointHeaderBytes));
  const auto hash_at = header.rfind("header fnv1a64 ");
  const bool padded = bytes.find_first_not_of('\0', header.size()) >= kCheckpointHeaderBytes;
  if (!magic || !padded || hash_at == std::string::npos ||
      header.compare(hash_at, std::string::npos,
                     fmt::format("header fnv1a64 {}\n", content_hash(header.substr(0, hash_at)))) !=
          0)
    damaged(path, "its header does not match its header checksum");
  std::int64_t version = 0;
  std::size_t size = 0;
  char checksum[17] = {};
  if (std::sscanf(header.c_str() + kMagic.size(), "version %ld\nbytes %zu\nchecksum fnv1a64 %16s",
                  &version, &size, checksum) != 3)
    damaged(path, "its header cannot be read");
  if (version != kCheckpointVersion) {
    h5::Handle file(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT));
    other_version(path, version,
                  file.valid() ? h5::read_attr_string(file.get(), "tool_version").value_or("")
                               : std::string());
  }
  if (bytes.size() != size)
    damaged(path, fmt::format("it holds {} bytes where its header says {} (truncated?)",
                              bytes.size(), size));
  ContentHash hash;
  hash.add(bytes.data() + kCheckpointHeaderBytes, bytes.size() - kCheckpointHeaderBytes);
  if (hash.hex() != checksum)
    damaged(path, fmt::format("checksum mismatch (the header says {}, the content hashes to {})",
                              checksum, hash.hex()));
}
}  // namespace

void ContentHash::add(const void* data, std::size_t size) {
  const auto* p = static_cast<const unsigned char*>(data);
  for (std::size_t i = 0; i < size; ++i) {
    state_ ^= p[i];
    state_ *= 1099511628211ull;
  }
}

std::string ContentHash::hex() const { return fmt::format("{:016x}", state_); }

std::string content_hash(std::string_view bytes) {
  ContentHash h;
  h.add(bytes.data(), bytes.size());
  return h.hex();
}

std::string resolve_beside(const std::string& checkpoint_path, const std::string& path) {
  namespace fs = std::filesystem;
  if (path.empty() || fs::path(path).is_absolute()) return path;
  return (fs::absolute(checkpoint_path).parent_path() / path).lexically_normal().string();
}

std::string relative_to_checkpoint(const std::string& checkpoint_path, const std::string& path) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::absolute(checkpoint_path).lexically_normal().parent_path();
  const fs::path rel = fs::absolute(path).lexically_normal().lexically_relative(dir);
  return rel.empty() ? fs::absolute(path).lexically_normal().string() : rel.string();
}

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
  try {
    write_entries(tmp, c);
    seal(tmp);
    std::error_code ec;
    std::filesystem::rename(tmp, path, ec);
    if (ec)
      throw RuntimeFailure(
          fmt::format("{}: cannot rename the new checkpoint into place: {}", path, ec.message()));
  } catch (...) {
    std::error_code ignored;
    std::filesystem::remove(tmp, ignored);
    throw;
  }
}

Checkpoint read_checkpoint(const std::string& path) {
  h5::silence_errors();
  if (!std::filesystem::is_regular_file(path))
    throw InputError(fmt::format("{}: no such checkpoint file", path));
  std::string bytes;
  {
    std::ifstream in(path, std::ios::binary);
    std::ostringstream ss;
    ss << in.rdbuf();
    if (!in) throw InputError(fmt::format("{}: cannot read the checkpoint file", path));
    bytes = std::move(ss).str();
  }
  check_header(path, bytes);
  bytes.clear();
  bytes.shrink_to_fit();
  h5::Handle file(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT));
  if (!file.valid()) damaged(path, "HDF5 cannot open it");
  const hid_t f = file.get();
  if (h5::read_attr_string(f, "format").value_or("") != kCheckpointFormat)
    damaged(path, fmt::format("its format attribute is not \"{}\"", kCheckpointFormat));
  Checkpoint c;
  c.source = path;
  c.tool_version = h5::read_attr_string(f, "tool_version").value_or("");
  const auto version = h5::read_attr_int(f, "version");
  if (version != kCheckpointVersion) other_version(path, version, c.tool_version);
  try {
    auto reals = h5::open_group(f, "reals");
    auto ints = h5::open_group(f, "ints");
    auto texts = h5::open_group(f, "texts");
    if (!reals.valid() || !ints.valid() || !texts.valid()) damaged(path, "its groups are missing");
    for (const auto& name : h5::member_names(reals.get()))
      c.reals[name] = h5::read_doubles(reals.get(), name);
    for (const auto& name : h5::member_names(ints.get()))
      c.ints[name] = h5::read_ints(ints.get(), name);
    for (const auto& name : h5::attr_names(texts.get()))
      c.texts[name] = h5::read_attr_string(texts.get(), name).value_or("");
  } catch (const RuntimeFailure& e) {
    damaged(path, e.what());
  }
  return c;
}

}  // namespace silosense::io
