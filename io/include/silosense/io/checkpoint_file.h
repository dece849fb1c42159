#pragma once
// Checkpoint files (docs/formats.md): the whole state of a run as named entries in one HDF5 file,
// with the format version and the silosense that wrote it.
// The writer builds the file beside its destination (PATH.tmp), syncs it to disk and renames it
// over PATH, so a run killed at any moment leaves either the previous checkpoint or the new one,
// never a torn file. The content is the writer's business (dem/ stores its engine and driver
// state); this file only knows names, numbers and text.
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace silosense::io {

inline constexpr const char* kCheckpointFormat = "silosense-checkpoint";
// 2: every scalar is an entry of its own, named by what it holds (1 packed them positionally).
// Bump it whenever an entry is added, removed, renamed or changes meaning.
inline constexpr int kCheckpointVersion = 2;

struct Checkpoint {
  std::map<std::string, std::vector<double>> reals;
  std::map<std::string, std::vector<std::int64_t>> ints;
  std::map<std::string, std::string> texts;
  std::string source;        // the file it was read from, for messages
  std::string tool_version;  // read: the silosense that wrote it (the writer stores its own)

  void put(const std::string& key, std::vector<double> values) { reals[key] = std::move(values); }
  void put(const std::string& key, std::vector<std::int64_t> values) {
    ints[key] = std::move(values);
  }
  void put(const std::string& key, std::string text) { texts[key] = std::move(text); }
  void put_real(const std::string& key, double value) { reals[key] = {value}; }
  void put_int(const std::string& key, std::int64_t value) { ints[key] = {value}; }

  // Typed reads; each throws InputError naming the file, the key and the fix when the entry is
  // absent or has another length than `size`.
  const std::vector<double>& reals_of(const std::string& key,
                                      std::optional<std::size_t> size = {}) const;
  const std::vector<std::int64_t>& ints_of(const std::string& key,
                                           std::optional<std::size_t> size = {}) const;
  const std::string& text(const std::string& key) const;
  double real(const std::string& key) const { return reals_of(key, 1)[0]; }
  std::int64_t integer(const std::string& key) const { return ints_of(key, 1)[0]; }
  bool has(const std::string& key) const {
    return reals.contains(key) || ints.contains(key) || texts.contains(key);
  }
};

// Writes `checkpoint` to `path` atomically (temp file, fsync, rename); RuntimeFailure on I/O
// errors (the previous checkpoint at `path`, if any, is then left as it was).
void write_checkpoint(const std::string& path, const Checkpoint& checkpoint);

// Reads a checkpoint; InputError naming the file when it is missing, not a checkpoint, or of
// another format version (checked before any entry is read, so an old checkpoint names its
// version and this build's).
Checkpoint read_checkpoint(const std::string& path);

}  // namespace silosense::io
