#pragma once
// The snapshot file (HDF5; layout in docs/formats.md): one file per run, written frame by frame
// and flushed so that a killed run leaves every finished frame readable, with an XDMF sidecar
// (RUN.xmf) that ParaView opens directly.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "silosense/io/snapshot.h"

namespace silosense::io {

class SnapshotWriter {
 public:
  enum class Mode { kCreate, kAppend };
  // kCreate truncates `path`; kAppend continues an existing run file (a resumed run) and keeps
  // its frames, history and numbering. Throws RuntimeFailure when the file cannot be written.
  SnapshotWriter(const std::string& path, const RunInfo& info, Mode mode = Mode::kCreate);
  ~SnapshotWriter();
  SnapshotWriter(const SnapshotWriter&) = delete;
  SnapshotWriter& operator=(const SnapshotWriter&) = delete;

  // Buffers one history sample; it reaches the file with the next frame or flush().
  void append_history(const HistorySample& sample);
  // Writes /frames/NNNNNN, the pending history, flushes the file and rewrites the XDMF sidecar.
  void write_frame(const Frame& frame);
  void flush();
  std::size_t frame_count() const;
  // History samples written or pending.
  std::size_t history_count() const;
  // A resumed run: drops the frames from index `frames` on and the history rows from `history`
  // on (what a killed run wrote after its last checkpoint), so numbering continues from there.
  void truncate(std::size_t frames, std::size_t history);
  const std::string& path() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

class SnapshotReader {
 public:
  // Opens the file read-only and without HDF5's lock (a run still being written is read at its
  // last flushed frame, a frame cut off mid-write skipped) and validates its root attributes,
  // /silo, /material and each frame's attributes; InputError naming the file, the object and
  // the attribute otherwise. Reads format versions 1 and 2.
  explicit SnapshotReader(const std::string& path);
  ~SnapshotReader();
  SnapshotReader(const SnapshotReader&) = delete;
  SnapshotReader& operator=(const SnapshotReader&) = delete;

  const RunInfo& info() const;
  const std::vector<FrameMeta>& frames() const;
  std::size_t frame_count() const { return frames().size(); }
  // Reads and validates frame `index` (shapes; finite positions and velocities within bounds;
  // radii positive and at most the silo radius); InputError naming the file, frame and dataset.
  Frame frame(std::size_t index) const;
  // The time series; InputError naming the dataset and row for a non-finite time, an infinite
  // value (NaN means unknown: imported runs) or a negative step or count.
  std::vector<HistorySample> history() const;
  const std::string& path() const;

 private:
  void open(const std::string& path);
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Path of the XDMF sidecar written beside a snapshot file: RUN.h5 -> RUN.xmf.
std::string xdmf_path_for(const std::string& h5_path);

}  // namespace silosense::io
