#pragma once
// Thin RAII and guarded helpers over the HDF5 C API, for the modules that read and write
// silosense's HDF5 files (io/, surface/). Include only from .cpp files that link HDF5.
//
// Reading: every attribute and dataset is checked before it is read (type class, size,
// dataspace), so a damaged file gives an io::InputError naming the file and the object instead
// of reaching the library's code paths that crash on garbage (variable-length strings in a
// damaged global heap). Writing: strings are fixed-length (no global heap), and a failed write
// names the file, the operation and HDF5's reason (io::RuntimeFailure).
#include <hdf5.h>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "silosense/io/snapshot.h"

namespace silosense::io::h5 {

// Owns one HDF5 identifier and closes it with the matching H5?close.
class Handle {
 public:
  Handle() = default;
  explicit Handle(hid_t id) : id_(id) {}
  ~Handle() { reset(); }
  Handle(Handle&& o) noexcept : id_(o.id_) { o.id_ = H5I_INVALID_HID; }
  Handle& operator=(Handle&& o) noexcept {
    if (this != &o) {
      reset();
      id_ = o.id_;
      o.id_ = H5I_INVALID_HID;
    }
    return *this;
  }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  hid_t get() const { return id_; }
  bool valid() const { return id_ >= 0; }
  void reset();
  // Gives up ownership without closing.
  hid_t release() {
    const hid_t id = id_;
    id_ = H5I_INVALID_HID;
    return id;
  }

 private:
  hid_t id_ = H5I_INVALID_HID;
};

// Turns off HDF5's own stderr error dump; we report errors ourselves.
void silence_errors();

// HDF5's reason for the last failed call, from its error stack (the system's message where
// HDF5 gives one, e.g. "File too large"); call before any other HDF5 call clears the stack.
std::string error_text();

// Files. create_file truncates `path` with the 1.8 file format (so that attributes larger than
// 64 KiB are stored) and a strong close degree (closing the file closes everything in it).
// open_file_readonly opens without HDF5's file lock, so a run that `simulate` is still writing
// can be read at its last flushed frame. Both return an invalid handle on failure.
// Objects are created without modification times, so the same content gives the same bytes.
Handle create_file(const std::string& path);
// A creation property list of `creation_class` (H5P_GROUP_CREATE, ...) without object times.
Handle untimed(hid_t creation_class);
Handle open_file_readonly(const std::string& path);
Handle open_file_readwrite(const std::string& path);

// Flushes and closes a file that was written; throws RuntimeFailure "cannot <what>: <reason>"
// when its last data or metadata cannot be written. Either way the handle is released.
void close_file(Handle& file, const std::string& what);

// Records that a file could not be closed (see h5_util.cpp: HDF5's exit handler is skipped).
void note_unclosed_file();

// True while another process holds the file open for writing (HDF5's exclusive lock), e.g. a
// `simulate` still running.
bool being_written(const std::string& path);

bool exists(hid_t loc, const std::string& name);
Handle open_group(hid_t loc, const std::string& name);
Handle create_group(hid_t loc, const std::string& name);

// Writers throw RuntimeFailure naming the object and HDF5's reason.
void write_attr(hid_t obj, const std::string& name, double value);
void write_attr(hid_t obj, const std::string& name, std::int64_t value);
// A fixed-length UTF-8 string, null-padded (h5py reads it as bytes: .decode()).
void write_attr(hid_t obj, const std::string& name, const std::string& value);

// Guarded readers: nullopt when the attribute is absent; InputError "<where>: attribute
// '<name>' ..." when it is present but not a single number (string) or cannot be read. `where`
// names the file and the object ("RUN.h5: /frames/000003"). Numbers are returned as read:
// range checks are the caller's.
std::optional<double> read_attr_double(hid_t obj, const std::string& name,
                                       const std::string& where);
std::optional<std::int64_t> read_attr_int(hid_t obj, const std::string& name,
                                          const std::string& where);
std::optional<std::string> read_attr_string(hid_t obj, const std::string& name,
                                            const std::string& where);
// The same without a place to name: nullopt when absent, of another kind or unreadable.
std::optional<double> read_attr_double(hid_t obj, const std::string& name);
std::optional<std::int64_t> read_attr_int(hid_t obj, const std::string& name);
std::optional<std::string> read_attr_string(hid_t obj, const std::string& name);

std::vector<std::string> attr_names(hid_t obj);

// The optional shape attributes of a /silo group (hopper_*, roof_angle_deg; docs/formats.md),
// absent for a flat floor and lid. read_silo_shape throws InputError naming `where` and the
// attribute for a partial hopper, a value out of range or an outlet outside the floor.
void write_silo_shape(hid_t silo_group, const SiloGeometry& silo);
void read_silo_shape(hid_t silo_group, const std::string& where, SiloGeometry& silo);
std::vector<std::string> member_names(hid_t group);

// Writes a dataset of shape (rows) or (rows, cols) from contiguous row-major data.
void write_doubles(hid_t loc, const std::string& name, const double* data, std::size_t rows,
                   std::size_t cols);
void write_ints(hid_t loc, const std::string& name, const std::int64_t* data, std::size_t rows);

// Shape of a dataset; empty when it is not a dataset.
std::vector<hsize_t> shape(hid_t loc, const std::string& name);
// Whole numeric datasets. The two-argument forms throw RuntimeFailure; with `where` they throw
// InputError "<where>: dataset '<name>' ..." for a dataset that is not numeric, too large for
// the file it sits in, or unreadable (damaged or truncated).
std::vector<double> read_doubles(hid_t loc, const std::string& name);
std::vector<std::int64_t> read_ints(hid_t loc, const std::string& name);
std::vector<double> read_doubles(hid_t loc, const std::string& name, const std::string& where);
std::vector<std::int64_t> read_ints(hid_t loc, const std::string& name, const std::string& where);

// Chunked, extendible 1-D datasets for time series.
void create_series(hid_t loc, const std::string& name, hid_t type);
void append_series(hid_t loc, const std::string& name, hid_t mem_type, const void* data,
                   std::size_t count);

}  // namespace silosense::io::h5
