#include "h5_util.h"

#include "silosense/io/errors.h"

namespace silosense::io::h5 {

void Handle::reset() {
  if (id_ < 0) return;
  switch (H5Iget_type(id_)) {
    case H5I_FILE:
      H5Fclose(id_);
      break;
    case H5I_GROUP:
      H5Gclose(id_);
      break;
    case H5I_DATASET:
      H5Dclose(id_);
      break;
    case H5I_DATASPACE:
      H5Sclose(id_);
      break;
    case H5I_DATATYPE:
      H5Tclose(id_);
      break;
    case H5I_ATTR:
      H5Aclose(id_);
      break;
    case H5I_GENPROP_LST:
      H5Pclose(id_);
      break;
    default:
      break;
  }
  id_ = H5I_INVALID_HID;
}

void silence_errors() { H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); }

namespace {
void check(herr_t status, const std::string& what) {
  if (status < 0) throw RuntimeFailure("HDF5: " + what + " failed");
}
}  // namespace

bool exists(hid_t loc, const std::string& name) {
  return H5Lexists(loc, name.c_str(), H5P_DEFAULT) > 0;
}

Handle open_group(hid_t loc, const std::string& name) {
  return Handle(H5Gopen2(loc, name.c_str(), H5P_DEFAULT));
}

Handle create_group(hid_t loc, const std::string& name) {
  Handle g(H5Gcreate2(loc, name.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT));
  if (!g.valid()) throw RuntimeFailure("HDF5: cannot create group " + name);
  return g;
}

namespace {
void write_scalar_attr(hid_t obj, const std::string& name, hid_t type, const void* value) {
  if (H5Aexists(obj, name.c_str()) > 0) H5Adelete(obj, name.c_str());
  Handle space(H5Screate(H5S_SCALAR));
  Handle attr(H5Acreate2(obj, name.c_str(), type, space.get(), H5P_DEFAULT, H5P_DEFAULT));
  if (!attr.valid()) throw RuntimeFailure("HDF5: cannot create attribute " + name);
  check(H5Awrite(attr.get(), type, value), "writing attribute " + name);
}
}  // namespace

void write_attr(hid_t obj, const std::string& name, double value) {
  write_scalar_attr(obj, name, H5T_NATIVE_DOUBLE, &value);
}
void write_attr(hid_t obj, const std::string& name, std::int64_t value) {
  write_scalar_attr(obj, name, H5T_NATIVE_INT64, &value);
}
void write_attr(hid_t obj, const std::string& name, const std::string& value) {
  // Variable-length UTF-8 string: what h5py reads back as str.
  Handle type(H5Tcopy(H5T_C_S1));
  H5Tset_size(type.get(), H5T_VARIABLE);
  H5Tset_cset(type.get(), H5T_CSET_UTF8);
  const char* c = value.c_str();
  write_scalar_attr(obj, name, type.get(), &c);
}

std::optional<double> read_attr_double(hid_t obj, const std::string& name) {
  if (H5Aexists(obj, name.c_str()) <= 0) return std::nullopt;
  Handle attr(H5Aopen(obj, name.c_str(), H5P_DEFAULT));
  Handle type(H5Aget_type(attr.get()));
  if (H5Tget_class(type.get()) != H5T_FLOAT && H5Tget_class(type.get()) != H5T_INTEGER)
    return std::nullopt;
  double v = 0.0;
  if (H5Aread(attr.get(), H5T_NATIVE_DOUBLE, &v) < 0) return std::nullopt;
  return v;
}

std::optional<std::int64_t> read_attr_int(hid_t obj, const std::string& name) {
  if (H5Aexists(obj, name.c_str()) <= 0) return std::nullopt;
  Handle attr(H5Aopen(obj, name.c_str(), H5P_DEFAULT));
  Handle type(H5Aget_type(attr.get()));
  if (H5Tget_class(type.get()) != H5T_INTEGER) return std::nullopt;
  std::int64_t v = 0;
  if (H5Aread(attr.get(), H5T_NATIVE_INT64, &v) < 0) return std::nullopt;
  return v;
}

std::optional<std::string> read_attr_string(hid_t obj, const std::string& name) {
  if (H5Aexists(obj, name.c_str()) <= 0) return std::nullopt;
  Handle attr(H5Aopen(obj, name.c_str(), H5P_DEFAULT));
  Handle type(H5Aget_type(attr.get()));
  if (H5Tget_class(type.get()) != H5T_STRING) return std::nullopt;
  if (H5Tis_variable_str(type.get()) > 0) {
    Handle mem(H5Tcopy(H5T_C_S1));
    H5Tset_size(mem.get(), H5T_VARIABLE);
    H5Tset_cset(mem.get(), H5Tget_cset(type.get()));
    char* c = nullptr;
    if (H5Aread(attr.get(), mem.get(), &c) < 0 || c == nullptr) return std::nullopt;
    std::string out(c);
    H5free_memory(c);
    return out;
  }
  std::string out(H5Tget_size(type.get()), '\0');
  if (H5Aread(attr.get(), type.get(), out.data()) < 0) return std::nullopt;
  out.resize(out.find('\0') == std::string::npos ? out.size() : out.find('\0'));
  return out;
}

namespace {
herr_t collect_attr(hid_t, const char* name, const H5A_info_t*, void* data) {
  static_cast<std::vector<std::string>*>(data)->emplace_back(name);
  return 0;
}
herr_t collect_link(hid_t, const char* name, const H5L_info_t*, void* data) {
  static_cast<std::vector<std::string>*>(data)->emplace_back(name);
  return 0;
}
}  // namespace

std::vector<std::string> attr_names(hid_t obj) {
  std::vector<std::string> names;
  H5Aiterate2(obj, H5_INDEX_NAME, H5_ITER_INC, nullptr, collect_attr, &names);
  return names;
}

std::vector<std::string> member_names(hid_t group) {
  std::vector<std::string> names;
  H5Literate(group, H5_INDEX_NAME, H5_ITER_INC, nullptr, collect_link, &names);
  return names;
}

namespace {
void write_array(hid_t loc, const std::string& name, hid_t type, const void* data, std::size_t rows,
                 std::size_t cols) {
  hsize_t dims[2] = {rows, cols};
  Handle space(H5Screate_simple(cols > 0 ? 2 : 1, dims, nullptr));
  Handle ds(
      H5Dcreate2(loc, name.c_str(), type, space.get(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT));
  if (!ds.valid()) throw RuntimeFailure("HDF5: cannot create dataset " + name);
  if (rows > 0) check(H5Dwrite(ds.get(), type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data), name);
}
}  // namespace

void write_doubles(hid_t loc, const std::string& name, const double* data, std::size_t rows,
                   std::size_t cols) {
  write_array(loc, name, H5T_NATIVE_DOUBLE, data, rows, cols);
}
void write_ints(hid_t loc, const std::string& name, const std::int64_t* data, std::size_t rows) {
  write_array(loc, name, H5T_NATIVE_INT64, data, rows, 0);
}

std::vector<hsize_t> shape(hid_t loc, const std::string& name) {
  if (!exists(loc, name)) return {};
  H5O_info_t info;
  if (H5Oget_info_by_name2(loc, name.c_str(), &info, H5O_INFO_BASIC, H5P_DEFAULT) < 0 ||
      info.type != H5O_TYPE_DATASET)
    return {};
  Handle ds(H5Dopen2(loc, name.c_str(), H5P_DEFAULT));
  Handle space(H5Dget_space(ds.get()));
  int rank = H5Sget_simple_extent_ndims(space.get());
  if (rank <= 0) return std::vector<hsize_t>{};
  std::vector<hsize_t> dims(static_cast<std::size_t>(rank));
  H5Sget_simple_extent_dims(space.get(), dims.data(), nullptr);
  return dims;
}

namespace {
template <typename T>
std::vector<T> read_all(hid_t loc, const std::string& name, hid_t mem_type) {
  Handle ds(H5Dopen2(loc, name.c_str(), H5P_DEFAULT));
  if (!ds.valid()) throw RuntimeFailure("cannot open dataset " + name);
  Handle space(H5Dget_space(ds.get()));
  const hssize_t n = H5Sget_simple_extent_npoints(space.get());
  std::vector<T> out(static_cast<std::size_t>(n < 0 ? 0 : n));
  if (!out.empty() && H5Dread(ds.get(), mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()) < 0)
    throw RuntimeFailure("cannot read dataset " + name + " (the file may be truncated)");
  return out;
}
}  // namespace

std::vector<double> read_doubles(hid_t loc, const std::string& name) {
  return read_all<double>(loc, name, H5T_NATIVE_DOUBLE);
}
std::vector<std::int64_t> read_ints(hid_t loc, const std::string& name) {
  return read_all<std::int64_t>(loc, name, H5T_NATIVE_INT64);
}

void create_series(hid_t loc, const std::string& name, hid_t type) {
  hsize_t dims[1] = {0};
  hsize_t maxdims[1] = {H5S_UNLIMITED};
  hsize_t chunk[1] = {1024};
  Handle space(H5Screate_simple(1, dims, maxdims));
  Handle plist(H5Pcreate(H5P_DATASET_CREATE));
  H5Pset_chunk(plist.get(), 1, chunk);
  Handle ds(
      H5Dcreate2(loc, name.c_str(), type, space.get(), H5P_DEFAULT, plist.get(), H5P_DEFAULT));
  if (!ds.valid()) throw RuntimeFailure("HDF5: cannot create series " + name);
}

void append_series(hid_t loc, const std::string& name, hid_t mem_type, const void* data,
                   std::size_t count) {
  if (count == 0) return;
  Handle ds(H5Dopen2(loc, name.c_str(), H5P_DEFAULT));
  if (!ds.valid()) throw RuntimeFailure("HDF5: cannot open series " + name);
  Handle space(H5Dget_space(ds.get()));
  hsize_t old_size = 0;
  H5Sget_simple_extent_dims(space.get(), &old_size, nullptr);
  hsize_t new_size = old_size + count;
  check(H5Dset_extent(ds.get(), &new_size), "extending " + name);
  Handle file_space(H5Dget_space(ds.get()));
  hsize_t start = old_size, n = count;
  H5Sselect_hyperslab(file_space.get(), H5S_SELECT_SET, &start, nullptr, &n, nullptr);
  Handle mem_space(H5Screate_simple(1, &n, nullptr));
  check(H5Dwrite(ds.get(), mem_type, mem_space.get(), file_space.get(), H5P_DEFAULT, data),
        "appending to " + name);
}

}  // namespace silosense::io::h5
