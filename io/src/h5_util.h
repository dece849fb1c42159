#pragma once
// Thin RAII and helpers over the HDF5 C API, private to io/.
#include <hdf5.h>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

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

 private:
  hid_t id_ = H5I_INVALID_HID;
};

// Turns off HDF5's own stderr error dump; we report errors ourselves.
void silence_errors();

bool exists(hid_t loc, const std::string& name);
Handle open_group(hid_t loc, const std::string& name);
Handle create_group(hid_t loc, const std::string& name);

void write_attr(hid_t obj, const std::string& name, double value);
void write_attr(hid_t obj, const std::string& name, std::int64_t value);
void write_attr(hid_t obj, const std::string& name, const std::string& value);
std::optional<double> read_attr_double(hid_t obj, const std::string& name);
std::optional<std::int64_t> read_attr_int(hid_t obj, const std::string& name);
std::optional<std::string> read_attr_string(hid_t obj, const std::string& name);
std::vector<std::string> attr_names(hid_t obj);
std::vector<std::string> member_names(hid_t group);

// Writes a dataset of shape (rows) or (rows, cols) from contiguous row-major data.
void write_doubles(hid_t loc, const std::string& name, const double* data, std::size_t rows,
                   std::size_t cols);
void write_ints(hid_t loc, const std::string& name, const std::int64_t* data, std::size_t rows);

// Shape of a dataset; empty when it is not a dataset.
std::vector<hsize_t> shape(hid_t loc, const std::string& name);
std::vector<double> read_doubles(hid_t loc, const std::string& name);
std::vector<std::int64_t> read_ints(hid_t loc, const std::string& name);

// Chunked, extendible 1-D datasets for time series.
void create_series(hid_t loc, const std::string& name, hid_t type);
void append_series(hid_t loc, const std::string& name, hid_t mem_type, const void* data,
                   std::size_t count);

}  // namespace silosense::io::h5
