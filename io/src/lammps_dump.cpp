#include "silosense/io/lammps_dump.h"

#include <fmt/core.h>
#include <zlib.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>
#include <numbers>
#include <string_view>
#include <system_error>

#include "silosense/io/errors.h"
#include "silosense/io/snapshot_file.h"

namespace silosense::io {

namespace {

// A damaged dump can produce one problem per line; past this many the rest are only counted.
constexpr std::size_t kMaxProblemsPerFrame = 10;
constexpr std::size_t kMaxNotes = 20;
// One file per timestep is LIGGGHTS' usual layout, so keep a few handles, not one per file.
constexpr std::size_t kMaxOpenFiles = 8;
constexpr const char* kDumpExample =
    "e.g. 'dump d all custom 1000 post/dump*.liggghts id type x y z vx vy vz omegax omegay "
    "omegaz radius'";

std::string_view trim(std::string_view s) {
  const auto b = s.find_first_not_of(" \t");
  if (b == std::string_view::npos) return {};
  const auto e = s.find_last_not_of(" \t");
  return s.substr(b, e - b + 1);
}

void split(std::string_view line, std::vector<std::string_view>& out) {
  out.clear();
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
    const std::size_t start = i;
    while (i < line.size() && line[i] != ' ' && line[i] != '\t') ++i;
    if (i > start) out.push_back(line.substr(start, i - start));
  }
}

// from_chars: locale-independent and exact; it rejects a leading '+', which C's printf never
// writes but a hand-edited dump may have.
bool parse_double(std::string_view s, double& v) {
  if (s.size() > 1 && s.front() == '+') s.remove_prefix(1);
  const char* end = s.data() + s.size();
  const auto [p, ec] = std::from_chars(s.data(), end, v);
  return ec == std::errc() && p == end;
}

bool parse_int(std::string_view s, std::int64_t& v) {
  if (s.size() > 1 && s.front() == '+') s.remove_prefix(1);
  const char* end = s.data() + s.size();
  const auto [p, ec] = std::from_chars(s.data(), end, v);
  return ec == std::errc() && p == end;
}

// Lines of a plain or gzip file through zlib, which reads uncompressed files transparently.
class GzLines {
 public:
  explicit GzLines(std::string path) : path_(std::move(path)) {
    file_ = gzopen(path_.c_str(), "rb");
    if (file_ != nullptr) gzbuffer(file_, 1U << 18);
  }
  ~GzLines() {
    if (file_ != nullptr) gzclose(file_);
  }
  GzLines(const GzLines&) = delete;
  GzLines& operator=(const GzLines&) = delete;

  bool is_open() const { return file_ != nullptr; }
  // 1-based number of the line last returned by next().
  std::size_t line() const { return line_no_; }
  // Uncompressed offset of the next line.
  std::int64_t tell() const { return static_cast<std::int64_t>(gztell(file_)); }
  bool seek(std::int64_t offset, std::size_t line) {
    line_no_ = line - 1;
    return gzseek(file_, static_cast<z_off_t>(offset), SEEK_SET) >= 0;
  }

  // The next line without its end of line; false at the end of the file. Throws InputError
  // when gzip data is damaged or cut off.
  bool next(std::string_view& out) {
    line_.clear();
    for (;;) {
      if (gzgets(file_, buf_, static_cast<int>(sizeof buf_)) == nullptr) {
        check_stream();
        if (line_.empty()) return false;
        break;  // the last line has no newline
      }
      // gzgets copies a NUL byte but strlen stops there: a chunk that neither ends the line, nor
      // fills the buffer, nor ends the file holds one (a binary or damaged file).
      const std::size_t got = std::strlen(buf_);
      if ((got == 0 || buf_[got - 1] != '\n') && got + 1 < sizeof buf_ && !gzeof(file_))
        throw InputError(fmt::format(
            "{}:{}: the line holds a NUL byte; this is not a LAMMPS/LIGGGHTS text dump, or it is "
            "damaged",
            path_, line_no_ + 1));
      line_.append(buf_, got);
      if (line_.size() > kMaxDumpLineBytes + 1)  // + 1: its end of line
        throw InputError(fmt::format(
            "{}:{}: the line is longer than {} MiB; this is not a LAMMPS/LIGGGHTS text dump, or "
            "it is damaged (a dump's lines are a few hundred bytes)",
            path_, line_no_ + 1, kMaxDumpLineBytes >> 20));
      if (!line_.empty() && line_.back() == '\n')
        break;  // else the line is longer than buf_: keep reading
    }
    ++line_no_;
    while (!line_.empty() && (line_.back() == '\n' || line_.back() == '\r')) line_.pop_back();
    out = line_;
    return true;
  }

 private:
  void check_stream() const {
    int err = Z_OK;
    const char* msg = gzerror(file_, &err);
    if (err != Z_OK && err != Z_STREAM_END)
      throw InputError(
          fmt::format("{}:{}: the gzip data is damaged or cut off (zlib: {}); copy "
                      "or compress the dump again",
                      path_, line_no_ + 1, msg));
  }

  std::string path_;
  gzFile file_ = nullptr;
  std::size_t line_no_ = 0;
  std::string line_;
  char buf_[1 << 16];
};

// Which ATOMS column holds what; -1 when absent.
struct ColumnMap {
  int id = -1;
  std::array<int, 3> position{-1, -1, -1};
  bool scaled = false;
  int radius = -1;
  bool diameter = false;
  std::array<int, 3> velocity{-1, -1, -1};
  std::array<int, 3> omega{-1, -1, -1};
  int mass = -1;
  int density = -1;
  std::size_t columns = 0;
};

int column_of(const std::vector<std::string>& cols, std::string_view name) {
  const auto it = std::find(cols.begin(), cols.end(), name);
  return it == cols.end() ? -1 : static_cast<int>(it - cols.begin());
}

// A vector given by three columns: all three or none. Returns the problem text, or "".
std::string map_triple(const std::vector<std::string>& cols,
                       const std::array<const char*, 3>& names, std::array<int, 3>& out) {
  int found = 0;
  for (std::size_t k = 0; k < 3; ++k) {
    out[k] = column_of(cols, names[k]);
    found += out[k] >= 0 ? 1 : 0;
  }
  if (found == 0 || found == 3) return "";
  return fmt::format("the ATOMS header has only some of {} {} {}; dump all three or none ({})",
                     names[0], names[1], names[2], kDumpExample);
}

// Fills `m` from the ATOMS header; returns the problem text, or "" when the columns suffice.
std::string map_columns(const DumpFrameInfo& f, ColumnMap& m) {
  const auto& cols = f.columns;
  m = ColumnMap{};
  m.columns = cols.size();
  m.id = column_of(cols, "id");
  if (m.id < 0)
    return fmt::format("the ATOMS header has no 'id' column; add it to the dump command ({})",
                       kDumpExample);
  const struct {
    std::array<const char*, 3> names;
    bool scaled;
  } position_sets[] = {{{"x", "y", "z"}, false},
                       {{"xu", "yu", "zu"}, false},
                       {{"xs", "ys", "zs"}, true},
                       {{"xsu", "ysu", "zsu"}, true}};
  bool have_position = false;
  for (const auto& set : position_sets) {
    std::array<int, 3> p{};
    for (std::size_t k = 0; k < 3; ++k) p[k] = column_of(cols, set.names[k]);
    if (p[0] >= 0 && p[1] >= 0 && p[2] >= 0) {
      m.position = p;
      m.scaled = set.scaled;
      have_position = true;
      break;
    }
  }
  if (!have_position)
    return fmt::format(
        "the ATOMS header has no positions; it needs x y z (or xu yu zu, or "
        "scaled xs ys zs) ({})",
        kDumpExample);
  if (m.scaled && (!f.has_box || f.triclinic))
    return "scaled positions (xs ys zs) need an orthogonal ITEM: BOX BOUNDS before ITEM: ATOMS; "
           "dump x y z instead";
  m.radius = column_of(cols, "radius");
  if (m.radius < 0) {
    m.radius = column_of(cols, "diameter");
    m.diameter = m.radius >= 0;
  }
  if (m.radius < 0)
    return fmt::format(
        "the ATOMS header has no 'radius' or 'diameter' column; add radius to "
        "the dump command ({})",
        kDumpExample);
  if (auto e = map_triple(cols, {"vx", "vy", "vz"}, m.velocity); !e.empty()) return e;
  if (auto e = map_triple(cols, {"omegax", "omegay", "omegaz"}, m.omega); !e.empty()) return e;
  m.mass = column_of(cols, "mass");
  m.density = column_of(cols, "density");
  return "";
}

// The header items gathered before an ITEM: ATOMS.
struct Header {
  bool any = false;
  std::size_t first_line = 0;
  std::optional<std::int64_t> timestep;
  std::optional<double> time_s;
  std::optional<std::size_t> atoms;
  std::size_t atoms_line = 0;
  std::array<double, 6> box{};
  bool has_box = false;
  bool triclinic = false;
};

struct ScanResult {
  std::vector<DumpFrameInfo> frames;
  Problems problems;
  std::vector<std::string> notes;
};

// First pass over one file: headers parsed, atom lines counted but not parsed. Stops at the
// first structural problem of the file (after it, line positions mean nothing).
void scan_file(std::size_t file_index, const std::string& path, const DumpReadOptions& options,
               ScanResult& out) {
  GzLines in(path);
  if (!in.is_open()) {
    out.problems.add(
        fmt::format("{}: cannot open the dump ({}); check the path", path, std::strerror(errno)));
    return;
  }
  Header h;
  std::size_t frames_in_file = 0;
  std::string_view line;
  std::vector<std::string_view> tok;
  auto fail = [&](std::size_t at, const std::string& what) {
    out.problems.add(fmt::format("{}:{}: {}", path, at, what));
  };
  auto timestep_text = [&] {
    return h.timestep ? fmt::format("timestep {}", *h.timestep) : std::string("a frame");
  };
  // The file ends inside the frame begun at h.first_line.
  auto cut_off = [&](const std::string& what) {
    if (options.allow_truncated) {
      out.notes.push_back(fmt::format("{}:{}: dropped the incomplete frame ({}): {}", path,
                                      h.first_line, timestep_text(), what));
      return;
    }
    fail(h.first_line, fmt::format("the dump ends inside the frame of {} ({}); the run was "
                                   "probably killed while writing it: delete that frame, or "
                                   "drop it with 'silosense import --allow-truncated'",
                                   timestep_text(), what));
  };
  // The line after an ITEM: line; false (problem recorded) at the end of the file.
  auto value_line = [&](const char* item, std::string_view& v) {
    if (in.next(v)) {
      v = trim(v);
      return true;
    }
    cut_off(fmt::format("no value after ITEM: {}", item));
    return false;
  };

  while (in.next(line)) {
    const std::string_view t = trim(line);
    if (t.empty()) continue;
    if (t.substr(0, 5) != "ITEM:") {
      if (frames_in_file > 0 && !h.any) {
        const auto& prev = out.frames.back();
        fail(in.line(), fmt::format("found '{:.40}' where the next ITEM: line should be: the "
                                    "frame of timestep {} (line {}) has more atom lines than "
                                    "the {} its NUMBER OF ATOMS announces; fix the count or the "
                                    "data",
                                    t, prev.timestep, prev.line, prev.atom_count));
      } else {
        fail(in.line(), fmt::format("expected an 'ITEM:' line, found '{:.40}'; this is not a "
                                    "LAMMPS/LIGGGHTS text dump (binary dumps are not read; plain "
                                    "text or gzip is)",
                                    t));
      }
      return;
    }
    const std::string_view item = trim(t.substr(5));
    if (!h.any) {
      h.any = true;
      h.first_line = in.line();
    }
    std::string_view v;
    if (item == "TIMESTEP") {
      if (h.timestep) {
        fail(in.line(), fmt::format("a second ITEM: TIMESTEP before the ITEM: ATOMS of the "
                                    "frame at line {}; that frame is incomplete: delete it",
                                    h.first_line));
        return;
      }
      if (!value_line("TIMESTEP", v)) return;
      std::int64_t ts = 0;
      if (!parse_int(v, ts)) {
        fail(in.line(), fmt::format("timestep '{:.40}' is not an integer", v));
        return;
      }
      h.timestep = ts;
    } else if (item == "TIME") {
      if (!value_line("TIME", v)) return;
      double time = 0.0;
      if (!parse_double(v, time) || !std::isfinite(time)) {
        fail(in.line(), fmt::format("time '{:.40}' is not a finite number", v));
        return;
      }
      h.time_s = time;
    } else if (item == "UNITS") {
      if (!value_line("UNITS", v)) return;
    } else if (item == "NUMBER OF ATOMS") {
      if (!value_line("NUMBER OF ATOMS", v)) return;
      std::int64_t n = 0;
      if (!parse_int(v, n) || n < 0) {
        fail(in.line(), fmt::format("NUMBER OF ATOMS '{:.40}' is not a count", v));
        return;
      }
      if (static_cast<std::uint64_t>(n) > kMaxDumpAtoms) {
        fail(in.line(), fmt::format("NUMBER OF ATOMS {} is more than the {} silosense reads in a "
                                    "frame; the dump is damaged, or import a smaller run",
                                    n, kMaxDumpAtoms));
        return;
      }
      h.atoms = static_cast<std::size_t>(n);
      h.atoms_line = in.line();
    } else if (item.substr(0, 10) == "BOX BOUNDS") {
      // "xy xz yz" in the item marks a triclinic box: a third number (the tilt) per line.
      h.triclinic = item.find("xy") != std::string_view::npos;
      const std::size_t want = h.triclinic ? 3 : 2;
      for (std::size_t k = 0; k < 3; ++k) {
        if (!value_line("BOX BOUNDS", v)) return;
        split(v, tok);
        double lo = 0.0, hi = 0.0, tilt = 0.0;
        if (tok.size() != want || !parse_double(tok[0], lo) || !parse_double(tok[1], hi) ||
            (want == 3 && !parse_double(tok[2], tilt))) {
          fail(in.line(), fmt::format("BOX BOUNDS line '{:.60}' should hold {} numbers", v, want));
          return;
        }
        const auto inside = [](double x) { return std::abs(x) <= kMaxDumpCoordinateM; };
        if (!inside(lo) || !inside(hi) || !inside(tilt) || lo > hi) {
          fail(in.line(),
               fmt::format("BOX BOUNDS line '{:.60}': bounds must be finite numbers lo <= hi "
                           "within {:g} m of the origin (units si); the dump is damaged",
                           v, kMaxDumpCoordinateM));
          return;
        }
        h.box[2 * k] = lo;
        h.box[2 * k + 1] = hi;
      }
      h.has_box = true;
    } else if (item.substr(0, 5) == "ATOMS") {
      if (!h.timestep || !h.atoms) {
        fail(in.line(),
             fmt::format("ITEM: ATOMS without {} before it in the frame begun at "
                         "line {}; the dump is damaged",
                         !h.timestep ? "ITEM: TIMESTEP" : "ITEM: NUMBER OF ATOMS", h.first_line));
        return;
      }
      DumpFrameInfo f;
      f.file_index = file_index;
      f.line = h.first_line;
      f.timestep = *h.timestep;
      f.time_s = h.time_s;
      f.atom_count = *h.atoms;
      f.box = h.box;
      f.has_box = h.has_box;
      f.triclinic = h.triclinic;
      split(item.substr(5), tok);
      for (const auto& c : tok) f.columns.emplace_back(c);
      ColumnMap m;
      if (const auto e = map_columns(f, m); !e.empty()) {
        fail(in.line(), e);
        return;
      }
      f.data_offset = in.tell();
      f.data_line = in.line() + 1;
      std::size_t k = 0;
      std::string_view a;
      for (; k < f.atom_count && in.next(a); ++k) {
        if (trim(a).substr(0, 5) == "ITEM:") {
          fail(in.line(), fmt::format("'{:.40}' inside the atom block of timestep {}: NUMBER OF "
                                      "ATOMS (line {}) says {} but only {} atom lines follow; "
                                      "fix the count or the data",
                                      trim(a), f.timestep, h.atoms_line, f.atom_count, k));
          return;
        }
      }
      if (k < f.atom_count) {
        cut_off(
            fmt::format("NUMBER OF ATOMS (line {}) announces {} atoms, the file ends after "
                        "{}",
                        h.atoms_line, f.atom_count, k));
        return;
      }
      out.frames.push_back(std::move(f));
      ++frames_in_file;
      h = Header{};
    } else {
      fail(in.line(), fmt::format("unknown section 'ITEM: {:.40}'; silosense reads atom dumps "
                                  "(dump custom or atom) with TIMESTEP, NUMBER OF ATOMS, BOX "
                                  "BOUNDS and ATOMS sections, not dump local",
                                  item));
      return;
    }
  }
  if (h.any) {
    cut_off("no ITEM: ATOMS block");
    return;
  }
  if (frames_in_file == 0)
    out.problems.add(
        fmt::format("{}: the file is empty; give a LAMMPS/LIGGGHTS text dump with "
                    "at least one ITEM: TIMESTEP",
                    path));
}

}  // namespace

struct LammpsDumpReader::Impl {
  std::vector<std::string> paths;
  std::vector<DumpFrameInfo> frames;
  std::vector<std::string> notes;
  struct OpenFile {
    std::size_t index;
    std::unique_ptr<GzLines> lines;
  };
  std::vector<OpenFile> open_files;  // least recently used first

  GzLines& open(std::size_t index) {
    auto it = std::find_if(open_files.begin(), open_files.end(),
                           [&](const OpenFile& o) { return o.index == index; });
    if (it != open_files.end()) {
      std::rotate(it, it + 1, open_files.end());
      return *open_files.back().lines;
    }
    if (open_files.size() >= kMaxOpenFiles) open_files.erase(open_files.begin());
    auto lines = std::make_unique<GzLines>(paths[index]);
    if (!lines->is_open())
      throw InputError(
          fmt::format("{}: cannot reopen the dump ({}); was it moved or deleted "
                      "during the import?",
                      paths[index], std::strerror(errno)));
    open_files.push_back({index, std::move(lines)});
    return *open_files.back().lines;
  }
};

LammpsDumpReader::LammpsDumpReader(std::vector<std::string> paths, DumpReadOptions options)
    : impl_(std::make_unique<Impl>()) {
  impl_->paths = std::move(paths);
  if (impl_->paths.empty()) throw InputError("no dump files given; name at least one");
  ScanResult scan;
  for (std::size_t i = 0; i < impl_->paths.size(); ++i)
    scan_file(i, impl_->paths[i], options, scan);
  scan.problems.throw_if_any();

  // Stable: frames of equal timestep stay in command-line and file order, so the first wins.
  auto& frames = scan.frames;
  std::stable_sort(
      frames.begin(), frames.end(),
      [](const DumpFrameInfo& a, const DumpFrameInfo& b) { return a.timestep < b.timestep; });
  std::size_t duplicates = 0;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    if (!impl_->frames.empty() && impl_->frames.back().timestep == frames[i].timestep) {
      const auto& kept = impl_->frames.back();
      if (++duplicates <= kMaxNotes)
        scan.notes.push_back(fmt::format(
            "{}:{}: timestep {} also at {}:{}; kept the first", impl_->paths[frames[i].file_index],
            frames[i].line, frames[i].timestep, impl_->paths[kept.file_index], kept.line));
      continue;
    }
    impl_->frames.push_back(std::move(frames[i]));
  }
  if (duplicates > kMaxNotes)
    scan.notes.push_back(
        fmt::format("... and {} more repeated timesteps skipped", duplicates - kMaxNotes));
  impl_->notes = std::move(scan.notes);
}

LammpsDumpReader::~LammpsDumpReader() = default;
const std::vector<std::string>& LammpsDumpReader::paths() const { return impl_->paths; }
const std::vector<DumpFrameInfo>& LammpsDumpReader::frames() const { return impl_->frames; }
const std::vector<std::string>& LammpsDumpReader::notes() const { return impl_->notes; }

DumpFrame LammpsDumpReader::read(std::size_t index) {
  const DumpFrameInfo& f = impl_->frames.at(index);
  const std::string& path = impl_->paths[f.file_index];
  ColumnMap m;
  map_columns(f, m);  // succeeded during the scan
  GzLines& in = impl_->open(f.file_index);
  if (!in.seek(f.data_offset, f.data_line))
    throw InputError(
        fmt::format("{}:{}: cannot seek back to timestep {}; was the file changed "
                    "during the import?",
                    path, f.data_line, f.timestep));
  const std::size_t n = f.atom_count;
  DumpFrame d;
  d.info = f;
  d.id.resize(n);
  d.position.resize(n);
  d.radius.resize(n);
  d.velocity.assign(n, Vec3{0.0, 0.0, 0.0});
  d.angular_velocity.assign(n, Vec3{0.0, 0.0, 0.0});
  const bool has_mass = m.mass >= 0 || m.density >= 0;
  if (has_mass) d.mass.resize(n);

  Problems problems;
  std::size_t unlisted = 0;
  auto bad = [&](const std::string& what) {
    if (problems.size() < kMaxProblemsPerFrame)
      problems.add(fmt::format("{}:{}: {}", path, in.line(), what));
    else
      ++unlisted;
  };
  std::vector<std::string_view> tok;
  std::string_view line;
  // A value that must parse and be finite; NaN (with a problem recorded) otherwise.
  auto number = [&](int col) {
    const auto c = static_cast<std::size_t>(col);
    double v = 0.0;
    if (!parse_double(tok[c], v)) {
      bad(
          fmt::format("column '{}' is '{:.40}', not a number; the dump is damaged or its ATOMS "
                      "header does not match the data",
                      f.columns[c], tok[c]));
      return std::numeric_limits<double>::quiet_NaN();
    }
    if (!std::isfinite(v)) {
      bad(
          fmt::format("column '{}' is {}; the run diverged before this frame, import the frames "
                      "before it",
                      f.columns[c], v));
      return std::numeric_limits<double>::quiet_NaN();
    }
    return v;
  };
  auto triple = [&](const std::array<int, 3>& cols, Vec3& out) {
    for (std::size_t k = 0; k < 3; ++k) out[k] = number(cols[k]);
  };
  // A coordinate (or radius) beyond kMaxDumpCoordinateM: a damaged value, or not SI units.
  auto far = [&](double v, int col) {
    if (std::abs(v) > kMaxDumpCoordinateM)
      bad(
          fmt::format("column '{}' is {:g}, more than {:g} m from the origin; the dump is damaged "
                      "or not in SI units (LIGGGHTS 'units si')",
                      f.columns[static_cast<std::size_t>(col)], v, kMaxDumpCoordinateM));
  };

  for (std::size_t i = 0; i < n; ++i) {
    if (!in.next(line)) {
      bad(fmt::format("the file ended inside timestep {}; was it changed during the import?",
                      f.timestep));
      break;
    }
    split(line, tok);
    if (tok.size() != m.columns) {
      bad(
          fmt::format("{} values, but the ATOMS header (line {}) names {} columns; the line is "
                      "cut short or the header does not match the data",
                      tok.size(), f.data_line - 1, m.columns));
      continue;
    }
    if (!parse_int(tok[static_cast<std::size_t>(m.id)], d.id[i]))
      bad(fmt::format("id '{:.40}' is not an integer", tok[static_cast<std::size_t>(m.id)]));
    triple(m.position, d.position[i]);
    if (m.scaled)
      for (std::size_t k = 0; k < 3; ++k)
        d.position[i][k] = f.box[2 * k] + d.position[i][k] * (f.box[2 * k + 1] - f.box[2 * k]);
    for (std::size_t k = 0; k < 3; ++k) far(d.position[i][k], m.position[k]);
    double r = number(m.radius);
    if (m.diameter) r *= 0.5;
    far(r, m.radius);
    if (r <= 0.0)
      bad(fmt::format("{} {} is not positive", f.columns[static_cast<std::size_t>(m.radius)], r));
    d.radius[i] = r;
    if (m.velocity[0] >= 0) triple(m.velocity, d.velocity[i]);
    if (m.omega[0] >= 0) triple(m.omega, d.angular_velocity[i]);
    if (m.mass >= 0) {
      d.mass[i] = number(m.mass);
    } else if (m.density >= 0) {
      d.mass[i] = number(m.density) * 4.0 / 3.0 * std::numbers::pi * r * r * r;
    }
    if (has_mass && d.mass[i] <= 0.0)
      bad(fmt::format("mass {} (from column '{}') is not positive", d.mass[i],
                      f.columns[static_cast<std::size_t>(m.mass >= 0 ? m.mass : m.density)]));
  }
  if (problems.empty()) {
    std::vector<std::int64_t> ids = d.id;
    std::sort(ids.begin(), ids.end());
    const auto dup = std::adjacent_find(ids.begin(), ids.end());
    if (dup != ids.end())
      problems.add(
          fmt::format("{}:{}: id {} occurs twice in timestep {}; a frame must list "
                      "each particle once",
                      path, f.line, *dup, f.timestep));
  }
  if (unlisted > 0)
    problems.add(
        fmt::format("{}: ... and {} more problems in timestep {}", path, unlisted, f.timestep));
  problems.throw_if_any();
  return d;
}

DumpImportSummary import_lammps_dumps(const std::vector<std::string>& dump_paths,
                                      const std::string& out_path, const RunInfo& info,
                                      const DumpImportOptions& options) {
  if (options.timestep_s && !(*options.timestep_s > 0.0 && std::isfinite(*options.timestep_s)))
    throw InputError(
        fmt::format("timestep_s = {} must be positive and finite (the dump's "
                    "time step in seconds)",
                    *options.timestep_s));
  if (options.density_kg_m3 &&
      !(*options.density_kg_m3 > 0.0 && std::isfinite(*options.density_kg_m3)))
    throw InputError(
        fmt::format("density_kg_m3 = {} must be positive and finite (the grains' "
                    "density in kg/m^3)",
                    *options.density_kg_m3));
  LammpsDumpReader reader(dump_paths, options.read);
  DumpImportSummary s;
  s.notes = reader.notes();
  s.frame_count = reader.frame_count();
  if (s.frame_count == 0)
    throw InputError(
        "the dumps hold no complete frame (all were dropped as truncated); "
        "nothing to import");

  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::unique_ptr<SnapshotWriter> writer;
  try {
    writer = std::make_unique<SnapshotWriter>(out_path, info);
    double peak_mass = 0.0;
    for (std::size_t i = 0; i < s.frame_count; ++i) {
      DumpFrame d = reader.read(i);
      const std::size_t n = d.size();
      Frame f;
      f.step = d.info.timestep;
      f.time_s = options.timestep_s ? static_cast<double>(d.info.timestep) * *options.timestep_s
                 : d.info.time_s    ? *d.info.time_s
                                    : static_cast<double>(d.info.timestep);
      f.id = std::move(d.id);
      f.position = std::move(d.position);
      for (auto& p : f.position)
        for (std::size_t k = 0; k < 3; ++k) p[k] += options.shift_m[k];
      f.radius = std::move(d.radius);
      f.velocity = std::move(d.velocity);
      f.angular_velocity = std::move(d.angular_velocity);

      HistorySample h;
      h.time_s = f.time_s;
      h.step = f.step;
      h.particles_inside = static_cast<std::int64_t>(n);
      h.mass_inside_kg = nan;
      h.kinetic_energy_j = nan;
      h.mechanical_ratio = nan;
      h.max_overlap_ratio = nan;
      h.contacts = -1;
      if (d.mass.empty() && options.density_kg_m3) {
        d.mass.resize(n);
        for (std::size_t k = 0; k < n; ++k) {
          const double r = f.radius[k];
          d.mass[k] = *options.density_kg_m3 * 4.0 / 3.0 * std::numbers::pi * r * r * r;
        }
      }
      if (!d.mass.empty() || (n == 0 && (s.has_mass || options.density_kg_m3))) {
        double total = 0.0, ke = 0.0;
        for (std::size_t k = 0; k < n; ++k) {
          const auto& v = f.velocity[k];
          const auto& w = f.angular_velocity[k];
          const double inertia = 0.4 * d.mass[k] * f.radius[k] * f.radius[k];  // solid sphere
          total += d.mass[k];
          ke += 0.5 * d.mass[k] * (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]) +
                0.5 * inertia * (w[0] * w[0] + w[1] * w[1] + w[2] * w[2]);
        }
        peak_mass = std::max(peak_mass, total);
        f.discharged_mass_kg = peak_mass - total;
        h.mass_inside_kg = total;
        h.kinetic_energy_j = ke;
        s.has_mass = true;
      }
      if (i == 0) {
        s.first_timestep = f.step;
        s.first_particle_count = n;
        if (info.silo)
          for (const auto& p : f.position)
            if (std::hypot(p[0], p[1]) > info.silo->radius_m) ++s.first_frame_outside_wall;
      }
      s.last_timestep = f.step;
      s.last_particle_count = n;
      writer->append_history(h);
      writer->write_frame(f);
      if (options.progress) options.progress(i + 1, s.frame_count);
    }
    writer.reset();
  } catch (...) {
    // A half-written run file would pass for a complete one; remove what we created.
    if (writer) {
      writer.reset();
      std::error_code ec;
      std::filesystem::remove(out_path, ec);
      std::filesystem::remove(xdmf_path_for(out_path), ec);
    }
    throw;
  }
  return s;
}

}  // namespace silosense::io
