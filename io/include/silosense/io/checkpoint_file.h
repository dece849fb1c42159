#pragma once
// Checkpoint files (docs/formats.md): the whole state of a run as named entries in one HDF5 file,
// with the format version and the silosense that wrote it, behind a 512-byte header (an HDF5
// user block) that holds the format, the version, the file's size and a checksum of every byte
// after the header, so a damaged or truncated checkpoint is refused before any entry is read.
// The writer builds the file beside its destination (PATH.tmp), syncs it to disk and renames it
// over PATH, so a run killed at any moment leaves either the previous checkpoint or the new one,
// never a torn file; on any failure it removes PATH.tmp. The content is the writer's business
// (dem/ stores its engine and driver state); this file only knows names, numbers and text.
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace silosense::io {

inline constexpr const char* kCheckpointFormat = "silosense-checkpoint";
// 3: the checksummed header; run.scenario_hash; cli.run_file; paths relative to the checkpoint.
// 2: every scalar is an entry of its own, named by what it holds (1 packed them positionally).
// Bump it whenever an entry is added, removed, renamed or changes meaning.
inline constexpr int kCheckpointVersion = 3;
// Bytes of the header before the HDF5 superblock.
inline constexpr std::size_t kCheckpointHeaderBytes = 512;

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
// errors (the previous checkpoint at `path`, if any, is then left as it was, and PATH.tmp is
// removed).
void write_checkpoint(const std::string& path, const Checkpoint& checkpoint);

// Reads a checkpoint; InputError naming the file when it is missing, not a checkpoint (foreign),
// damaged (header, size or checksum wrong: "the file is damaged; resume from an earlier
// checkpoint or run afresh"), or of another format version. All of it is checked before any
// entry is read, so an old checkpoint names its version and this build's.
Checkpoint read_checkpoint(const std::string& path);

// FNV-1a, 64 bits, as 16 hex digits: the checkpoint's checksum and its scenario hash.
std::string content_hash(std::string_view bytes);

// Streaming form of content_hash: feed bytes in order, then hex().
class ContentHash {
 public:
  void add(const void* data, std::size_t size);
  std::string hex() const;

 private:
  std::uint64_t state_ = 14695981039346656037ull;
};

// `path` resolved against the checkpoint's folder (a checkpoint stores its run file and output
// relative to itself, so a resume works from any working directory and after the folder moved).
std::string resolve_beside(const std::string& checkpoint_path, const std::string& path);
// `path` made relative to the folder of `checkpoint_path` (both made absolute first).
std::string relative_to_checkpoint(const std::string& checkpoint_path, const std::string& path);

}  // namespace silosense::io
