#include "silosense/io/h5_util.h"

#include <fcntl.h>
#include <fmt/format.h>
#include <poll.h>
#include <sys/file.h>
#include <sys/wait.h>
#include <unistd.h>
#include <zlib.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <type_traits>

#include "silosense/io/errors.h"

namespace silosense::io::h5 {

namespace {

// HDF5 1.10 keeps the identifier of a file whose H5Fclose failed (its last metadata could not
// be written: a full disk), with the file's structures already half freed; its exit handler
// (H5close at exit) then closes it again and crashes. So the library's own handler is replaced
// by one that terminates the library only when every file closed cleanly; after a failed close
// the process leaves the rest to the system (the file itself is removed by its writer).
std::atomic<bool> g_unclosed_file{false};

void terminate_library() {
  if (!g_unclosed_file.load()) H5close();
}

const bool kExitHandlerInstalled = [] {
  H5dont_atexit();
  std::atexit(terminate_library);
  return true;
}();

}  // namespace

void note_unclosed_file() {
  (void)kExitHandlerInstalled;
  g_unclosed_file.store(true);
}

void Handle::reset() {
  if (id_ < 0) return;
  switch (H5Iget_type(id_)) {
    case H5I_FILE:
      if (H5Fclose(id_) < 0) note_unclosed_file();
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

herr_t collect_error(unsigned, const H5E_error2_t* e, void* data) {
  auto* out = static_cast<std::vector<std::string>*>(data);
  if (e->desc != nullptr && *e->desc != '\0') out->emplace_back(e->desc);
  return 0;
}

}  // namespace

std::string error_text() {
  std::vector<std::string> descs;
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_DOWNWARD, collect_error, &descs);
  // The system's reason, where a driver call failed ("..., error message = 'File too large', ...").
  for (auto it = descs.rbegin(); it != descs.rend(); ++it) {
    const auto at = it->find("error message = '");
    if (at == std::string::npos) continue;
    const auto from = at + 17;
    const auto to = it->find('\'', from);
    return it->substr(from, to == std::string::npos ? std::string::npos : to - from);
  }
  if (descs.empty()) return "HDF5 gave no reason";
  // The innermost message is the most specific one.
  return descs.back();
}

namespace {

void check(herr_t status, const std::string& what) {
  if (status < 0) throw RuntimeFailure(fmt::format("cannot {}: {}", what, error_text()));
}

Handle file_access(bool locking) {
  Handle fapl(H5Pcreate(H5P_FILE_ACCESS));
  H5Pset_libver_bounds(fapl.get(), H5F_LIBVER_V18, H5F_LIBVER_V18);
  H5Pset_fclose_degree(fapl.get(), H5F_CLOSE_STRONG);
  if (!locking) H5Pset_file_locking(fapl.get(), false, true);
  return fapl;
}

}  // namespace

Handle untimed(hid_t creation_class) {
  Handle plist(H5Pcreate(creation_class));
  H5Pset_obj_track_times(plist.get(), false);
  return plist;
}

Handle create_file(const std::string& path) {
  const Handle fapl = file_access(true);
  const Handle fcpl = untimed(H5P_FILE_CREATE);
  return Handle(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, fcpl.get(), fapl.get()));
}

Handle open_file_readonly(const std::string& path) {
  const Handle fapl = file_access(false);
  return Handle(H5Fopen(path.c_str(), H5F_ACC_RDONLY, fapl.get()));
}

Handle open_file_readwrite(const std::string& path) {
  const Handle fapl = file_access(true);
  return Handle(H5Fopen(path.c_str(), H5F_ACC_RDWR, fapl.get()));
}

void close_file(Handle& file, const std::string& what) {
  if (!file.valid()) return;
  if (H5Fflush(file.get(), H5F_SCOPE_GLOBAL) < 0) {
    const std::string reason = error_text();
    file.reset();
    throw RuntimeFailure(fmt::format("cannot {}: {}", what, reason));
  }
  const hid_t id = file.release();
  if (H5Fclose(id) < 0) {
    const std::string reason = error_text();
    note_unclosed_file();
    throw RuntimeFailure(fmt::format("cannot {}: {}", what, reason));
  }
}

bool being_written(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return false;
  const bool locked = ::flock(fd, LOCK_SH | LOCK_NB) != 0 && errno == EWOULDBLOCK;
  if (!locked) ::flock(fd, LOCK_UN);
  ::close(fd);
  return locked;
}

bool exists(hid_t loc, const std::string& name) {
  return H5Lexists(loc, name.c_str(), H5P_DEFAULT) > 0;
}

Handle open_group(hid_t loc, const std::string& name) {
  return Handle(H5Gopen2(loc, name.c_str(), H5P_DEFAULT));
}

Handle create_group(hid_t loc, const std::string& name) {
  const Handle gcpl = untimed(H5P_GROUP_CREATE);
  Handle g(H5Gcreate2(loc, name.c_str(), H5P_DEFAULT, gcpl.get(), H5P_DEFAULT));
  if (!g.valid())
    throw RuntimeFailure(fmt::format("cannot create group {}: {}", name, error_text()));
  return g;
}

namespace {

void write_scalar_attr(hid_t obj, const std::string& name, hid_t type, const void* value) {
  if (H5Aexists(obj, name.c_str()) > 0) H5Adelete(obj, name.c_str());
  Handle space(H5Screate(H5S_SCALAR));
  Handle attr(H5Acreate2(obj, name.c_str(), type, space.get(), H5P_DEFAULT, H5P_DEFAULT));
  if (!attr.valid())
    throw RuntimeFailure(fmt::format("cannot create attribute {}: {}", name, error_text()));
  check(H5Awrite(attr.get(), type, value), "write attribute " + name);
}

// The largest string or dataset the readers accept, against a damaged size field: a run's
// scenario text is a few KiB, a frame a few MiB.
constexpr std::size_t kMaxStringBytes = std::size_t{64} << 20;

}  // namespace

void write_attr(hid_t obj, const std::string& name, double value) {
  write_scalar_attr(obj, name, H5T_NATIVE_DOUBLE, &value);
}
void write_attr(hid_t obj, const std::string& name, std::int64_t value) {
  write_scalar_attr(obj, name, H5T_NATIVE_INT64, &value);
}
void write_attr(hid_t obj, const std::string& name, const std::string& value) {
  // Fixed-length: a variable-length string lives in the file's global heap, whose damage
  // crashes HDF5's reader (1.10) instead of failing the read.
  Handle type(H5Tcopy(H5T_C_S1));
  H5Tset_size(type.get(), std::max<std::size_t>(1, value.size()));
  H5Tset_strpad(type.get(), H5T_STR_NULLPAD);
  H5Tset_cset(type.get(), H5T_CSET_UTF8);
  const std::string data = value.empty() ? std::string(1, '\0') : value;
  if (H5Aexists(obj, name.c_str()) > 0) H5Adelete(obj, name.c_str());
  Handle space(H5Screate(H5S_SCALAR));
  Handle attr(H5Acreate2(obj, name.c_str(), type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT));
  if (!attr.valid() && value.size() > 60000) {
    // A file in the 1.6 format (created elsewhere without create_file) cannot hold an attribute
    // over 64 KiB; there the long text goes to the global heap as before.
    Handle vl(H5Tcopy(H5T_C_S1));
    H5Tset_size(vl.get(), H5T_VARIABLE);
    H5Tset_cset(vl.get(), H5T_CSET_UTF8);
    const char* c = value.c_str();
    write_scalar_attr(obj, name, vl.get(), &c);
    return;
  }
  if (!attr.valid())
    throw RuntimeFailure(fmt::format("cannot create attribute {}: {}", name, error_text()));
  check(H5Awrite(attr.get(), type.get(), data.data()), "write attribute " + name);
}

namespace {

// The attribute `name` of `obj`, open, once it is known to hold one element; nullopt when
// absent. Throws InputError naming `where` otherwise.
std::optional<Handle> open_single_attr(hid_t obj, const std::string& name,
                                       const std::string& where) {
  const htri_t there = H5Aexists(obj, name.c_str());
  if (there == 0) return std::nullopt;
  Handle attr(there > 0 ? H5Aopen(obj, name.c_str(), H5P_DEFAULT) : H5I_INVALID_HID);
  if (!attr.valid())
    throw InputError(fmt::format(
        "{}: attribute '{}' cannot be read ({}); the file is damaged: restore it or write it "
        "again",
        where, name, error_text()));
  Handle space(H5Aget_space(attr.get()));
  const H5S_class_t cls = space.valid() ? H5Sget_simple_extent_type(space.get()) : H5S_NO_CLASS;
  const hssize_t n = space.valid() ? H5Sget_simple_extent_npoints(space.get()) : -1;
  if (!(cls == H5S_SCALAR || (cls == H5S_SIMPLE && n == 1)))
    throw InputError(
        fmt::format("{}: attribute '{}' holds {} values, not one; the file is damaged or was not "
                    "written by silosense",
                    where, name, n < 0 ? std::string("no readable") : std::to_string(n)));
  return std::optional<Handle>(std::move(attr));
}

[[noreturn]] void wrong_kind(const std::string& where, const std::string& name, const char* want) {
  throw InputError(
      fmt::format("{}: attribute '{}' is not {}; the file is damaged or was not written by "
                  "silosense",
                  where, name, want));
}

[[noreturn]] void unreadable_attr(const std::string& where, const std::string& name) {
  throw InputError(fmt::format(
      "{}: attribute '{}' cannot be read ({}); the file is damaged: restore it or write it again",
      where, name, error_text()));
}

// Reads a variable-length string (files of format version 1) in a child process: HDF5 1.10
// reads it from the global heap without checking the heap's sizes, so a damaged heap can
// crash the reading process. The child sends the text through a pipe; a child that dies,
// fails or takes over 10 s means a damaged attribute.
std::optional<std::string> read_variable_string(hid_t attr, hid_t file_type) {
  Handle mem(H5Tcopy(H5T_C_S1));
  H5Tset_size(mem.get(), H5T_VARIABLE);
  H5Tset_cset(mem.get(), H5Tget_cset(file_type));
  int fds[2];
  if (::pipe(fds) != 0) return std::nullopt;
  std::fflush(nullptr);
  const pid_t pid = ::fork();
  if (pid < 0) {
    ::close(fds[0]);
    ::close(fds[1]);
    return std::nullopt;
  }
  if (pid == 0) {
    ::close(fds[0]);
    const int null = ::open("/dev/null", O_WRONLY);
    if (null >= 0) ::dup2(null, STDERR_FILENO);
    char* c = nullptr;
    if (H5Aread(attr, mem.get(), &c) < 0 || c == nullptr) ::_exit(3);
    const std::size_t n = ::strnlen(c, kMaxStringBytes + 1);
    if (n > kMaxStringBytes) ::_exit(4);
    std::size_t done = 0;
    while (done < n) {
      const ssize_t w = ::write(fds[1], c + done, n - done);
      if (w <= 0) ::_exit(5);
      done += static_cast<std::size_t>(w);
    }
    ::_exit(0);
  }
  ::close(fds[1]);
  std::string out;
  char buf[65536];
  bool timed_out = false;
  for (;;) {
    pollfd p{fds[0], POLLIN, 0};
    const int ready = ::poll(&p, 1, 10000);
    if (ready == 0) {
      timed_out = true;
      break;
    }
    if (ready < 0) {
      if (errno == EINTR) continue;
      break;
    }
    const ssize_t r = ::read(fds[0], buf, sizeof buf);
    if (r < 0 && errno == EINTR) continue;
    if (r <= 0) break;
    out.append(buf, static_cast<std::size_t>(r));
    if (out.size() > kMaxStringBytes) break;
  }
  ::close(fds[0]);
  if (timed_out) ::kill(pid, SIGKILL);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (timed_out || !WIFEXITED(status) || WEXITSTATUS(status) != 0) return std::nullopt;
  return out;
}

}  // namespace

std::optional<double> read_attr_double(hid_t obj, const std::string& name,
                                       const std::string& where) {
  const auto attr = open_single_attr(obj, name, where);
  if (!attr) return std::nullopt;
  Handle type(H5Aget_type(attr->get()));
  const H5T_class_t cls = H5Tget_class(type.get());
  if ((cls != H5T_FLOAT && cls != H5T_INTEGER) || H5Tget_size(type.get()) > 16)
    wrong_kind(where, name, "a number");
  double v = 0.0;
  if (H5Aread(attr->get(), H5T_NATIVE_DOUBLE, &v) < 0) unreadable_attr(where, name);
  return v;
}

std::optional<std::int64_t> read_attr_int(hid_t obj, const std::string& name,
                                          const std::string& where) {
  const auto attr = open_single_attr(obj, name, where);
  if (!attr) return std::nullopt;
  Handle type(H5Aget_type(attr->get()));
  if (H5Tget_class(type.get()) != H5T_INTEGER || H5Tget_size(type.get()) > 8)
    wrong_kind(where, name, "an integer");
  std::int64_t v = 0;
  if (H5Aread(attr->get(), H5T_NATIVE_INT64, &v) < 0) unreadable_attr(where, name);
  return v;
}

std::optional<std::string> read_attr_string(hid_t obj, const std::string& name,
                                            const std::string& where) {
  const auto attr = open_single_attr(obj, name, where);
  if (!attr) return std::nullopt;
  Handle type(H5Aget_type(attr->get()));
  if (H5Tget_class(type.get()) != H5T_STRING) wrong_kind(where, name, "a string");
  if (H5Tis_variable_str(type.get()) > 0) {
    auto s = read_variable_string(attr->get(), type.get());
    if (!s)
      throw InputError(fmt::format(
          "{}: attribute '{}' (a variable-length string) cannot be read: the file is damaged; "
          "restore it or write it again",
          where, name));
    return s;
  }
  const std::size_t size = H5Tget_size(type.get());
  if (size == 0 || size > kMaxStringBytes)
    throw InputError(fmt::format(
        "{}: attribute '{}' claims a string of {} bytes; the file is damaged: restore it or "
        "write it again",
        where, name, size));
  // Read as stored (no conversion), then cut at the first null (null-terminated or -padded).
  std::string out(size, '\0');
  Handle mem(H5Tcopy(type.get()));
  if (H5Aread(attr->get(), mem.get(), out.data()) < 0) unreadable_attr(where, name);
  const auto end = out.find('\0');
  if (end != std::string::npos) out.resize(end);
  return out;
}

std::optional<double> read_attr_double(hid_t obj, const std::string& name) {
  try {
    return read_attr_double(obj, name, "");
  } catch (const InputError&) {
    return std::nullopt;
  }
}
std::optional<std::int64_t> read_attr_int(hid_t obj, const std::string& name) {
  try {
    return read_attr_int(obj, name, "");
  } catch (const InputError&) {
    return std::nullopt;
  }
}
std::optional<std::string> read_attr_string(hid_t obj, const std::string& name) {
  try {
    return read_attr_string(obj, name, "");
  } catch (const InputError&) {
    return std::nullopt;
  }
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
  const Handle dcpl = untimed(H5P_DATASET_CREATE);
  Handle ds(H5Dcreate2(loc, name.c_str(), type, space.get(), H5P_DEFAULT, dcpl.get(), H5P_DEFAULT));
  if (!ds.valid())
    throw RuntimeFailure(fmt::format("cannot create dataset {}: {}", name, error_text()));
  if (rows > 0)
    check(H5Dwrite(ds.get(), type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data), "write " + name);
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
  Handle space(ds.valid() ? H5Dget_space(ds.get()) : H5I_INVALID_HID);
  const int rank = space.valid() ? H5Sget_simple_extent_ndims(space.get()) : -1;
  if (rank <= 0 || rank > 32) return std::vector<hsize_t>{};
  std::vector<hsize_t> dims(static_cast<std::size_t>(rank));
  H5Sget_simple_extent_dims(space.get(), dims.data(), nullptr);
  return dims;
}

namespace {

// Bytes a dataset may claim: its file's size times a margin for compression (a grid of NaN
// outside the wall deflates well), and never less than 64 MiB.
std::uint64_t plausible_bytes(hid_t loc) {
  hsize_t file_size = 0;
  const Handle file(H5Iget_file_id(loc));
  if (file.valid()) H5Fget_filesize(file.get(), &file_size);
  return std::max<std::uint64_t>(std::uint64_t{64} << 20, std::uint64_t{1024} * file_size);
}

// Each chunk of a chunked dataset, checked before libhdf5 reads it (1.10 copies past its buffers
// on a chunk whose stored size is wrong): an unfiltered chunk must store exactly its bytes; a
// deflated one must inflate to exactly them. An empty string when all are sound.
std::string damaged_chunk(hid_t ds, hid_t dcpl, std::size_t element) {
  const int nfilters = H5Pget_nfilters(dcpl);
  Handle space(H5Dget_space(ds));
  hsize_t chunks = 0;
  if (nfilters < 0 || !space.valid() || H5Dget_num_chunks(ds, space.get(), &chunks) < 0)
    return "has an unreadable chunk index";
  const int rank = H5Pget_chunk(dcpl, 0, nullptr);
  if (rank <= 0 || rank > 8) return "has an unreadable chunk shape";
  hsize_t dims[8] = {};
  H5Pget_chunk(dcpl, rank, dims);
  hsize_t bytes = element;
  for (int i = 0; i < rank; ++i) bytes *= dims[i];
  if (bytes == 0 || bytes > (hsize_t{1} << 31)) return "has a bad chunk shape";
  for (int f = 0; f < nfilters; ++f) {
    unsigned flags = 0, config = 0;
    std::size_t nvalues = 0;
    char name[64];
    if (H5Pget_filter2(dcpl, static_cast<unsigned>(f), &flags, &nvalues, nullptr, sizeof name, name,
                       &config) != H5Z_FILTER_DEFLATE)
      return "uses a filter other than deflate";
  }
  std::vector<unsigned char> raw, plain(static_cast<std::size_t>(bytes));
  for (hsize_t c = 0; c < chunks; ++c) {
    hsize_t offset[8] = {}, size = 0;
    unsigned mask = 0;
    haddr_t addr = 0;
    if (H5Dget_chunk_info(ds, space.get(), c, offset, &mask, &addr, &size) < 0)
      return fmt::format("chunk {} is unreadable", c);
    if (nfilters == 0 || mask != 0) {
      if (size != bytes) return fmt::format("chunk {} stores {} of its {} bytes", c, size, bytes);
      continue;
    }
    if (size == 0 || size > 2 * bytes + 1024) return fmt::format("chunk {} has a bad size", c);
    raw.resize(static_cast<std::size_t>(size));
    std::uint32_t filters = 0;
    if (H5Dread_chunk(ds, H5P_DEFAULT, offset, &filters, raw.data()) < 0)
      return fmt::format("chunk {} cannot be read", c);
    uLongf out = static_cast<uLongf>(bytes);
    if (uncompress(plain.data(), &out, raw.data(), static_cast<uLong>(size)) != Z_OK ||
        out != bytes)
      return fmt::format("chunk {} does not inflate to its {} bytes", c, bytes);
  }
  return "";
}

template <typename T>
std::vector<T> read_all(hid_t loc, const std::string& name, hid_t mem_type,
                        const std::string* where) {
  const auto fail = [&](const std::string& why) -> std::vector<T> {
    if (where == nullptr)
      throw RuntimeFailure(fmt::format("cannot read dataset {}: {}", name, why));
    throw InputError(
        fmt::format("{}: dataset '{}' {}; the file is damaged or truncated: restore "
                    "it or write it again",
                    *where, name, why));
  };
  Handle ds(H5Dopen2(loc, name.c_str(), H5P_DEFAULT));
  if (!ds.valid()) return fail(fmt::format("cannot be opened ({})", error_text()));
  Handle type(H5Dget_type(ds.get()));
  const H5T_class_t cls = type.valid() ? H5Tget_class(type.get()) : H5T_NO_CLASS;
  if (cls != H5T_FLOAT && cls != H5T_INTEGER) return fail("is not numeric");
  if (std::is_integral_v<T> && cls != H5T_INTEGER) return fail("is not integer");
  Handle space(H5Dget_space(ds.get()));
  const hssize_t n = space.valid() ? H5Sget_simple_extent_npoints(space.get()) : -1;
  if (n < 0) return fail("has no readable shape");
  if (static_cast<std::uint64_t>(n) > plausible_bytes(loc) / sizeof(T))
    return fail(fmt::format("claims {} values, more than the file can hold", n));
  // A compact or contiguous dataset stores exactly its values: a layout message claiming other
  // storage is damaged, and libhdf5 1.10 would copy past its buffer reading it.
  const Handle dcpl(H5Dget_create_plist(ds.get()));
  const H5D_layout_t layout = dcpl.valid() ? H5Pget_layout(dcpl.get()) : H5D_LAYOUT_ERROR;
  if (layout == H5D_LAYOUT_ERROR) return fail("has no readable layout");
  const std::size_t element = type.valid() ? H5Tget_size(type.get()) : 0;
  if ((layout == H5D_COMPACT || layout == H5D_CONTIGUOUS) && n > 0 &&
      H5Dget_storage_size(ds.get()) != static_cast<hsize_t>(n) * element)
    return fail(fmt::format("stores {} bytes for {} values of {} bytes",
                            H5Dget_storage_size(ds.get()), n, element));
  if (layout == H5D_CHUNKED && n > 0) {
    const std::string bad = damaged_chunk(ds.get(), dcpl.get(), element);
    if (!bad.empty()) return fail(bad);
  }
  std::vector<T> out(static_cast<std::size_t>(n));
  if (!out.empty() && H5Dread(ds.get(), mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()) < 0)
    return fail(fmt::format("cannot be read ({})", error_text()));
  return out;
}
}  // namespace

std::vector<double> read_doubles(hid_t loc, const std::string& name) {
  return read_all<double>(loc, name, H5T_NATIVE_DOUBLE, nullptr);
}
std::vector<std::int64_t> read_ints(hid_t loc, const std::string& name) {
  return read_all<std::int64_t>(loc, name, H5T_NATIVE_INT64, nullptr);
}
std::vector<double> read_doubles(hid_t loc, const std::string& name, const std::string& where) {
  return read_all<double>(loc, name, H5T_NATIVE_DOUBLE, &where);
}
std::vector<std::int64_t> read_ints(hid_t loc, const std::string& name, const std::string& where) {
  return read_all<std::int64_t>(loc, name, H5T_NATIVE_INT64, &where);
}

void create_series(hid_t loc, const std::string& name, hid_t type) {
  hsize_t dims[1] = {0};
  hsize_t maxdims[1] = {H5S_UNLIMITED};
  hsize_t chunk[1] = {1024};
  Handle space(H5Screate_simple(1, dims, maxdims));
  Handle plist = untimed(H5P_DATASET_CREATE);
  H5Pset_chunk(plist.get(), 1, chunk);
  Handle ds(
      H5Dcreate2(loc, name.c_str(), type, space.get(), H5P_DEFAULT, plist.get(), H5P_DEFAULT));
  if (!ds.valid())
    throw RuntimeFailure(fmt::format("cannot create series {}: {}", name, error_text()));
}

void append_series(hid_t loc, const std::string& name, hid_t mem_type, const void* data,
                   std::size_t count) {
  if (count == 0) return;
  Handle ds(H5Dopen2(loc, name.c_str(), H5P_DEFAULT));
  if (!ds.valid())
    throw RuntimeFailure(fmt::format("cannot open series {}: {}", name, error_text()));
  Handle space(H5Dget_space(ds.get()));
  hsize_t old_size = 0;
  H5Sget_simple_extent_dims(space.get(), &old_size, nullptr);
  hsize_t new_size = old_size + count;
  check(H5Dset_extent(ds.get(), &new_size), "extend " + name);
  Handle file_space(H5Dget_space(ds.get()));
  hsize_t start = old_size, n = count;
  H5Sselect_hyperslab(file_space.get(), H5S_SELECT_SET, &start, nullptr, &n, nullptr);
  Handle mem_space(H5Screate_simple(1, &n, nullptr));
  check(H5Dwrite(ds.get(), mem_type, mem_space.get(), file_space.get(), H5P_DEFAULT, data),
        "append to " + name);
}

}  // namespace silosense::io::h5
