// HDF5 files (run files, surface files): damaged values and structure are refused naming the
// file, the object and the frame (exit 2); damaged bytes never crash the reader; a full disk is
// a clean failure (exit 1) with no crash at exit and no half file; an emptied silo (a frame
// without particles) is accepted; a run still being written can be read.
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <nlohmann/json.hpp>
#include <thread>

#include "matrix.h"

namespace silosense::test {
namespace {

namespace fs = std::filesystem;

// Runs a python3 + h5py program in `dir` (the file is opened as `f`, read-write).
void h5py_edit(const std::string& dir, const std::string& file, const std::string& body) {
  ASSERT_FALSE(std::string_view(SILOSENSE_PYTHON).empty()) << "python3-h5py is needed";
  const std::string script = (fs::path(dir) / "edit_h5.py").string();
  put_text(script,
           "import h5py, numpy as np\nnan = float('nan')\ninf = float('inf')\n"
           "f = h5py.File('" +
               file + "', 'r+')\n" + body + "\nf.close()\n");
  const std::string cmd = fmt::format("cd {} && {} edit_h5.py 2>&1", quoted(dir), SILOSENSE_PYTHON);
  const int status = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << "h5py edit failed:\n" << body;
  fs::remove(script);
}

std::function<void(const std::string&)> edit(const std::string& file, const std::string& body) {
  return [file, body](const std::string& dir) { h5py_edit(dir, file, body); };
}

void truncate_to(const std::string& path, double fraction_or_bytes) {
  std::string t = file_text(path);
  const std::size_t n = fraction_or_bytes < 1.0
                            ? static_cast<std::size_t>(fraction_or_bytes * double(t.size()))
                            : static_cast<std::size_t>(fraction_or_bytes);
  ASSERT_LT(n, t.size());
  t.resize(n);
  put_text(path, t);
}

// Offset of `what` in the file (first occurrence), or -1.
long find_in(const std::string& path, const std::string& what) {
  const auto at = file_text(path).find(what);
  return at == std::string::npos ? -1 : static_cast<long>(at);
}

// A value that is not a good number, as python, and its label.
struct Bad {
  const char* label;
  const char* python;
};
constexpr Bad kNonFinite[] = {{"nan", "nan"}, {"inf", "inf"}, {"neg_inf", "-inf"}};

// Runs `args` under a file size limit of `kib` KiB with SIGXFSZ ignored, so that writes past
// it fail with EFBIG, as on a full disk. The matrix runs the binary itself, so the case runs
// `--version` there and the limited run in its check.
// `temporaries_checked` false leaves *.tmp files out of the check (the checkpoint writer's own
// temporary file is its concern, tests/apps/test_simulate_resume.cpp).
Case full_disk(const std::string& name, std::vector<std::string> fixtures, std::string args,
               int kib, std::vector<std::string> message, std::vector<std::string> absent,
               bool temporaries_checked = true) {
  Case c;
  c.name = name;
  c.fixtures = std::move(fixtures);
  c.args = "--version";
  c.exit_code = 0;
  // A guard against a hang only: a simulation under the sanitizers needs a minute or more to
  // reach its first frame.
  c.timeout_s = 240;
  c.check = [args, kib, message, absent, temporaries_checked](const std::string& dir,
                                                              const RunResult&) {
    const std::string cmd = fmt::format(
        "cd {} && timeout -s KILL 240 bash -c \"trap '' XFSZ; ulimit -f {}; exec {} {}\" "
        ">disk_out.txt 2>disk_err.txt",
        quoted(dir), kib, quoted(kSilosense), args);
    const int status = std::system(cmd.c_str());
    const std::string err = file_text((fs::path(dir) / "disk_err.txt").string());
    ASSERT_TRUE(WIFEXITED(status)) << "silosense " << args << " did not exit\n" << err;
    EXPECT_EQ(WEXITSTATUS(status), 1)
        << "silosense " << args << " (file size limit " << kib << " KiB)\n"
        << err;
    for (const char* crash : {"AddressSanitizer", "runtime error:", "terminate called",
                              "Segmentation fault", "HDF5-DIAG", "core dumped"})
      EXPECT_EQ(err.find(crash), std::string::npos) << crash << "\n" << err;
    for (const auto& m : message)
      EXPECT_NE(err.find(m), std::string::npos) << "message lacks \"" << m << "\":\n" << err;
    for (const auto& f : absent)
      EXPECT_FALSE(fs::exists(fs::path(dir) / f)) << f << " should not exist after a full disk";
    for (const auto& e : fs::directory_iterator(dir)) {
      const std::string n = e.path().filename().string();
      EXPECT_FALSE((temporaries_checked && n.ends_with(".tmp")) || n.ends_with(".part"))
          << "left behind: " << n;
    }
  };
  return c;
}

// Damaged snapshot values: inspect and volume refuse them (exit 2) naming file, object, item.
void snapshot_value_cases(std::vector<Case>& v) {
  const auto frame_attr = [&](const std::string& name, const std::string& attr,
                              const std::string& value, std::vector<std::string> message) {
    v.push_back({.name = name,
                 .fixtures = {"tiny.h5"},
                 .setup = edit("tiny.h5", "f['frames/000001'].attrs['" + attr + "'] = " + value),
                 .args = "inspect tiny.h5",
                 .exit_code = 2,
                 .message = message});
  };
  for (const Bad& b : kNonFinite)
    frame_attr(fmt::format("silent_snapshot_frame_time_{}", b.label), "time_s",
               std::string("np.float64(") + b.python + ")",
               {"tiny.h5", "frame 000001", "'time_s'"});
  frame_attr("silent_snapshot_frame_time_huge", "time_s", "1e300",
             {"tiny.h5", "frame 000001", "'time_s'", "outside"});
  frame_attr("silent_snapshot_frame_step_negative", "step", "np.int64(-5)",
             {"tiny.h5", "frame 000001", "'step'", "negative"});
  frame_attr("silent_snapshot_frame_discharged_nan", "discharged_mass_kg", "nan",
             {"tiny.h5", "frame 000001", "'discharged_mass_kg'"});
  frame_attr("silent_snapshot_frame_discharged_negative", "discharged_mass_kg", "-1.0",
             {"tiny.h5", "frame 000001", "'discharged_mass_kg'"});
  frame_attr("strict_snapshot_frame_time_is_text", "time_s", "np.bytes_(b'soon')",
             {"tiny.h5", "frame 000001", "'time_s'", "not a number"});
  frame_attr("strict_snapshot_frame_time_is_array", "time_s", "np.array([1.0, 2.0])",
             {"tiny.h5", "frame 000001", "'time_s'", "holds 2 values"});

  // Frame time through volume too: the reader refuses before any surface is computed.
  v.push_back({.name = "silent_volume_frame_time_nan",
               .fixtures = {"tiny.h5"},
               .setup = edit("tiny.h5", "f['frames/000002'].attrs['time_s'] = nan"),
               .args = "volume tiny.h5 -o s.h5",
               .exit_code = 2,
               .message = {"tiny.h5", "frame 000002", "'time_s'"},
               .absent = {"s.h5"}});

  const auto silo_attr = [&](const std::string& name, const std::string& where,
                             const std::string& attr, const std::string& value,
                             const std::string& command) {
    v.push_back({.name = name,
                 .fixtures = {"tiny.h5"},
                 .setup = edit("tiny.h5", "f['" + where + "'].attrs['" + attr + "'] = " + value),
                 .args = command + " tiny.h5",
                 .exit_code = 2,
                 .message = {"tiny.h5", "/" + where, "'" + attr + "'"}});
  };
  silo_attr("silent_snapshot_silo_radius_nan", "silo", "radius_m", "nan", "inspect");
  silo_attr("silent_snapshot_silo_radius_zero", "silo", "radius_m", "0.0", "inspect");
  silo_attr("silent_snapshot_silo_radius_negative", "silo", "radius_m", "-0.15", "volume");
  silo_attr("silent_snapshot_silo_radius_huge", "silo", "radius_m", "1e300", "volume");
  silo_attr("silent_snapshot_silo_height_nan", "silo", "height_m", "nan", "inspect");
  silo_attr("silent_snapshot_silo_height_zero", "silo", "height_m", "0.0", "volume");
  silo_attr("silent_snapshot_silo_floor_inf", "silo", "floor_z_m", "inf", "inspect");
  silo_attr("silent_snapshot_gate_center_nan", "silo/gates/000", "center_x_m", "nan", "inspect");
  silo_attr("silent_snapshot_gate_size_negative", "silo/gates/000", "size_x_m", "-0.1", "volume");
  silo_attr("silent_snapshot_gate_radius_inf", "silo/gates/000", "radius_m", "inf", "inspect");
  silo_attr("silent_snapshot_gate_open_time_nan", "silo/gates/000", "open_time_s", "nan",
            "inspect");
  silo_attr("strict_snapshot_gate_shape_unknown", "silo/gates/000", "shape", "np.bytes_(b'hex')",
            "inspect");
  silo_attr("silent_snapshot_material_nan", "material/grain", "friction", "nan", "inspect");

  // Per-particle datasets: one bad value in frame 000001, particle 3.
  const auto dataset = [&](const std::string& name, const std::string& ds, const std::string& index,
                           const std::string& value, const std::string& command) {
    v.push_back({.name = name,
                 .fixtures = {"tiny.h5"},
                 .setup = edit("tiny.h5", "d = f['frames/000001/" + ds + "']\na = d[()]\na" +
                                              index + " = " + value + "\nd[...] = a"),
                 .args = command,
                 .exit_code = 2,
                 .message = {"tiny.h5", "frame 000001", "'" + ds + "'", "particle 3"}});
  };
  for (const Bad& b : kNonFinite) {
    dataset(fmt::format("silent_snapshot_position_{}", b.label), "position", "[3, 2]", b.python,
            "inspect tiny.h5");
    dataset(fmt::format("silent_snapshot_radius_{}", b.label), "radius", "[3]", b.python,
            "inspect tiny.h5");
    dataset(fmt::format("silent_snapshot_velocity_{}", b.label), "velocity", "[3, 0]", b.python,
            "inspect tiny.h5");
  }
  dataset("silent_snapshot_position_huge", "position", "[3, 0]", "1e300", "inspect tiny.h5");
  dataset("silent_volume_position_nan", "position", "[3, 1]", "nan", "volume tiny.h5");
  dataset("silent_snapshot_radius_zero", "radius", "[3]", "0.0", "inspect tiny.h5");
  dataset("silent_snapshot_radius_negative", "radius", "[3]", "-0.01", "inspect tiny.h5");
  dataset("silent_snapshot_radius_huge", "radius", "[3]", "1e300", "inspect tiny.h5");
  dataset("silent_snapshot_radius_beyond_silo", "radius", "[3]", "0.5", "inspect tiny.h5");
  dataset("silent_volume_radius_huge", "radius", "[3]", "1e300", "volume tiny.h5");
  dataset("silent_snapshot_velocity_huge", "velocity", "[3, 2]", "1e300", "inspect tiny.h5");
  dataset("silent_snapshot_angular_velocity_nan", "angular_velocity", "[3, 1]", "nan",
          "inspect tiny.h5");

  // Structure: wrong kinds and shapes of the frame's datasets.
  const auto restructure = [&](const std::string& name, const std::string& body,
                               std::vector<std::string> message) {
    v.push_back({.name = name,
                 .fixtures = {"tiny.h5"},
                 .setup = edit("tiny.h5", body),
                 .args = "inspect tiny.h5",
                 .exit_code = 2,
                 .message = message});
  };
  restructure("strict_snapshot_position_two_columns",
              "g = f['frames/000001']\na = g['position'][:, :2]\ndel g['position']\n"
              "g['position'] = a",
              {"tiny.h5", "frame 000001", "'position'", "expected"});
  restructure("strict_snapshot_radius_missing_mid_run", "del f['frames/000001/radius']",
              {"tiny.h5", "frame 000001", "'radius'"});
  restructure("strict_snapshot_id_is_float",
              "g = f['frames/000001']\na = g['id'][()].astype('f8')\ndel g['id']\ng['id'] = a",
              {"tiny.h5", "frame 000001", "'id'", "not integer"});
  restructure("strict_snapshot_radius_is_text",
              "g = f['frames/000001']\nn = len(g['id'])\ndel g['radius']\n"
              "g['radius'] = np.array([b'r'] * n)",
              {"tiny.h5", "frame 000001", "'radius'", "not numeric"});
  restructure("strict_snapshot_format_foreign", "f.attrs['format'] = np.bytes_(b'other')",
              {"tiny.h5", "'format'", "not a silosense snapshot file"});
  restructure("strict_snapshot_version_future", "f.attrs['version'] = np.int64(99)",
              {"tiny.h5", "version 99", "upgrade"});
  restructure("strict_snapshot_version_is_text", "f.attrs['version'] = np.bytes_(b'2')",
              {"tiny.h5", "'version'", "not an integer"});
  restructure("strict_snapshot_format_is_number", "f.attrs['format'] = 3.5",
              {"tiny.h5", "'format'", "not a string"});
  restructure("strict_snapshot_frames_missing", "del f['frames']", {"tiny.h5", "/frames"});

  // History: times must be finite, counts not negative; NaN means unknown (imported runs).
  const auto history = [&](const std::string& name, const std::string& column,
                           const std::string& value, std::vector<std::string> message) {
    restructure(name,
                "d = f['history/" + column + "']\na = d[()]\na[2] = " + value + "\nd[...] = a",
                message);
  };
  history("silent_snapshot_history_time_nan", "time_s", "nan",
          {"tiny.h5", "/history", "'time_s'", "row 2"});
  history("silent_snapshot_history_time_inf", "time_s", "inf",
          {"tiny.h5", "/history", "'time_s'", "row 2"});
  history("silent_snapshot_history_mass_inf", "mass_inside_kg", "inf",
          {"tiny.h5", "/history", "'mass_inside_kg'", "row 2"});
  history("silent_snapshot_history_step_negative", "step", "-4",
          {"tiny.h5", "/history", "'step'", "row 2"});
  history("silent_snapshot_history_inside_negative", "particles_inside", "-1",
          {"tiny.h5", "/history", "'particles_inside'", "row 2"});
  v.push_back({.name = "ok_snapshot_history_mass_unknown",
               .fixtures = {"tiny.h5"},
               .setup = edit("tiny.h5",
                             "d = f['history/mass_inside_kg']\na = d[()]\na[2] = nan\nd[...] = a"),
               .args = "inspect tiny.h5",
               .exit_code = 0});
}

// Files written by the previous version (variable-length strings) are read; a damaged global
// heap (where those strings live) is refused, never a crash.
void old_format_cases(std::vector<Case>& v) {
  const std::string to_v1 =
      "f.attrs['version'] = np.int64(1)\n"
      "for k in ('format', 'scenario_name', 'scenario', 'tool_version'):\n"
      "    s = f.attrs[k].decode()\n    del f.attrs[k]\n    f.attrs[k] = s\n"
      "for g in f['silo/gates'].values():\n"
      "    for k in ('name', 'shape'):\n"
      "        s = g.attrs[k].decode()\n        del g.attrs[k]\n        g.attrs[k] = s\n";
  v.push_back({.name = "ok_inspect_version1_file",
               .fixtures = {"tiny.h5"},
               .setup = edit("tiny.h5", to_v1),
               .args = "inspect tiny.h5",
               .exit_code = 0,
               .check = [](const std::string&, const RunResult& r) {
                 EXPECT_NE(r.out.find("version 1"), std::string::npos) << r.out;
                 EXPECT_NE(r.out.find("tiny_silo"), std::string::npos) << r.out;
               }});
  v.push_back({.name = "ok_volume_version1_file",
               .fixtures = {"tiny.h5"},
               .setup = edit("tiny.h5", to_v1),
               .args = "volume tiny.h5",
               .exit_code = 0});
  // The global heap collection ("GCOL") holds the strings: damage its object headers.
  for (const int at : {8, 16, 17, 24, 32, 40}) {
    v.push_back({.name = fmt::format("crash_inspect_version1_heap_damaged_{}", at),
                 .fixtures = {"tiny.h5"},
                 .setup =
                     [to_v1, at](const std::string& dir) {
                       h5py_edit(dir, "tiny.h5", to_v1);
                       const std::string path = dir + "/tiny.h5";
                       const long gcol = find_in(path, "GCOL");
                       ASSERT_GE(gcol, 0) << "no global heap in the version-1 file";
                       std::string t = file_text(path);
                       for (int k = 0; k < 4; ++k) t[gcol + at + k] = static_cast<char>(0xff);
                       put_text(path, t);
                     },
                 .args = "inspect tiny.h5",
                 .exit_code = 2,
                 .message = {"tiny.h5"}});
  }
}

// Truncated and byte-flipped files: a clear refusal (exit 2), never a crash.
void damaged_bytes_cases(std::vector<Case>& v) {
  for (const auto& [label, keep] : {std::pair{"10_bytes", 10.0}, std::pair{"1_kib", 1024.0},
                                    std::pair{"half", 0.5}, std::pair{"90_percent", 0.9}}) {
    v.push_back({.name = fmt::format("crash_inspect_run_truncated_{}", label),
                 .fixtures = {"tiny.h5"},
                 .setup = [k = keep](const std::string& dir) { truncate_to(dir + "/tiny.h5", k); },
                 .args = "inspect tiny.h5",
                 .exit_code = 2,
                 .message = {"tiny.h5"}});
    v.push_back(
        {.name = fmt::format("crash_inspect_surfaces_truncated_{}", label),
         .fixtures = {"tiny.surfaces.h5"},
         .setup = [k = keep](const std::string& dir) { truncate_to(dir + "/tiny.surfaces.h5", k); },
         .args = "inspect tiny.surfaces.h5",
         .exit_code = 2,
         .message = {"tiny.surfaces.h5"}});
  }
  v.push_back({.name = "crash_volume_run_truncated_half",
               .fixtures = {"tiny.h5"},
               .setup = [](const std::string& dir) { truncate_to(dir + "/tiny.h5", 0.5); },
               .args = "volume tiny.h5 -o s.h5",
               .exit_code = 2,
               .message = {"tiny.h5"},
               .absent = {"s.h5"}});
  // The HDF5 signature and the superblock.
  for (const long at : {0L, 3L, 8L}) {
    v.push_back({.name = fmt::format("crash_inspect_run_flipped_superblock_{}", at),
                 .fixtures = {"tiny.h5"},
                 .setup = [at](const std::string& dir) { flip_byte(dir + "/tiny.h5", at); },
                 .args = "inspect tiny.h5",
                 .exit_code = 2,
                 .message = {"tiny.h5", "not a readable HDF5 file"}});
  }
  // A sweep of flips over the whole file: each run ends with 0 or 2, and no crash. (Many flips
  // land in raw data, where a number may still pass.)
  for (const auto& [file, command] :
       {std::pair{std::string("tiny.h5"), std::string("inspect")},
        std::pair{std::string("tiny.surfaces.h5"), std::string("inspect")}}) {
    v.push_back(
        {.name = fmt::format("crash_{}_flip_sweep", file == "tiny.h5" ? "run" : "surfaces"),
         .fixtures = {file},
         .args = "--version",
         .exit_code = 0,
         .timeout_s = 120,
         .check = [file, command](const std::string& dir, const RunResult&) {
           const std::string path = dir + "/" + file;
           const std::string good = file_text(path);
           const long n = static_cast<long>(good.size());
           for (int k = 1; k <= 24; ++k) {
             const long at = (n * k) / 25 + 7 * k;
             put_text(path, good);
             flip_byte(path, at);
             const std::string cmd =
                 fmt::format("cd {} && timeout -s KILL 30 {} {} {} >/dev/null 2>flip_err.txt",
                             quoted(dir), quoted(kSilosense), command, file);
             const int status = std::system(cmd.c_str());
             const std::string err = file_text(dir + "/flip_err.txt");
             ASSERT_TRUE(WIFEXITED(status)) << "flip at " << at << ": crashed\n" << err;
             const int code = WEXITSTATUS(status);
             EXPECT_TRUE(code == 0 || code == 2) << "flip at " << at << ": exit " << code << "\n"
                                                 << err;
             for (const char* crash : {"AddressSanitizer", "runtime error:", "HDF5-DIAG"})
               EXPECT_EQ(err.find(crash), std::string::npos) << "flip at " << at << "\n" << err;
             if (code == 2) {
               EXPECT_NE(err.find(file), std::string::npos) << err;
             }
           }
           put_text(path, good);
         }});
  }
}

// Damaged surface files: every reader (inspect, optimize, sensors) refuses them naming the
// file, the frame and the attribute or dataset.
void surface_cases(std::vector<Case>& v) {
  const auto surf = [&](const std::string& name, const std::string& body,
                        std::vector<std::string> message,
                        const std::string& command = "inspect tiny.surfaces.h5") {
    v.push_back({.name = name,
                 .fixtures = {"tiny.surfaces.h5"},
                 .setup = edit("tiny.surfaces.h5", body),
                 .args = command,
                 .exit_code = 2,
                 .message = message,
                 .absent = {"l.json"}});
  };
  const auto attr = [&](const std::string& name, const std::string& key, const std::string& value,
                        const std::string& command = "inspect tiny.surfaces.h5") {
    surf(name, "f['frames/000001'].attrs['" + key + "'] = " + value,
         {"tiny.surfaces.h5", "/frames/000001", key}, command);
  };
  for (const Bad& b : kNonFinite) {
    attr(fmt::format("silent_surface_time_{}", b.label), "time_s", b.python);
    attr(fmt::format("silent_surface_origin_x_{}", b.label), "origin_x_m", b.python);
    attr(fmt::format("silent_surface_spacing_{}", b.label), "spacing_m", b.python);
    attr(fmt::format("silent_surface_reference_volume_{}", b.label), "reference_volume_m3",
         b.python);
    attr(fmt::format("silent_surface_radius_{}", b.label), "silo_radius_m", b.python);
  }
  attr("silent_surface_origin_y_huge", "origin_y_m", "1e300");
  attr("silent_surface_origin_shifted", "origin_x_m", "0.5");
  attr("silent_surface_spacing_zero", "spacing_m", "0.0");
  attr("silent_surface_spacing_negative", "spacing_m", "-0.01");
  attr("silent_surface_spacing_tiny", "spacing_m", "1e-12");
  attr("silent_surface_spacing_huge", "spacing_m", "1e5");
  attr("silent_surface_reference_volume_negative", "reference_volume_m3", "-0.01");
  attr("silent_surface_radius_zero", "silo_radius_m", "0.0");
  attr("silent_surface_radius_wrong", "silo_radius_m", "0.3");
  attr("silent_optimize_surface_radius_wrong", "silo_radius_m", "0.3",
       "optimize tiny.surfaces.h5 --validate none --sensors 1 -o l.json");
  attr("silent_optimize_surface_spacing_nan", "spacing_m", "nan",
       "optimize tiny.surfaces.h5 --validate none --sensors 1 -o l.json");
  attr("strict_surface_time_is_text", "time_s", "np.bytes_(b'x')");
  const auto heights = [&](const std::string& name, const std::string& value,
                           const std::string& command = "inspect tiny.surfaces.h5") {
    surf(name,
         "d = f['frames/000001/height_m']\na = d[()]\na[a.shape[0] // 2, a.shape[1] // 2] = " +
             value + "\nd[...] = a",
         {"tiny.surfaces.h5", "/frames/000001", "height_m", "node"}, command);
  };
  for (const Bad& b : kNonFinite)
    heights(fmt::format("silent_surface_height_{}", b.label), b.python);
  heights("silent_surface_height_huge", "1e300");
  heights("silent_optimize_surface_height_nan", "nan",
          "optimize tiny.surfaces.h5 --validate none --sensors 1 -o l.json");
  const auto grid = [&](const std::string& name, const std::string& shape) {
    surf(name, "g = f['frames/000001']\ndel g['height_m']\ng['height_m'] = np.zeros(" + shape + ")",
         {"tiny.surfaces.h5", "/frames/000001", "height_m"});
  };
  grid("silent_surface_grid_one_node", "(1, 1)");
  grid("silent_surface_grid_empty", "(0, 0)");
  grid("silent_surface_grid_too_small", "(4, 4)");
  grid("strict_surface_grid_1d", "(10,)");
  surf("strict_surface_height_missing", "del f['frames/000001/height_m']",
       {"tiny.surfaces.h5", "/frames/000001", "height_m"});
  surf("silent_surface_silo_radius_nan", "f['silo'].attrs['radius_m'] = nan",
       {"tiny.surfaces.h5", "/silo", "radius_m"});
  surf("silent_surface_gate_size_nan", "f['silo/gates/000'].attrs['size_y_m'] = nan",
       {"tiny.surfaces.h5", "/silo/gates/000", "size_y_m"});
  surf("strict_surface_version_future", "f.attrs['version'] = np.int64(7)",
       {"tiny.surfaces.h5", "version 7", "not supported"});
  surf("strict_surface_format_number", "f.attrs['format'] = 1.0", {"tiny.surfaces.h5", "'format'"});
}

// An emptied silo: a frame without particles is a surface on the floor with volume 0.
void empty_frame_cases(std::vector<Case>& v) {
  const std::string empty_last =
      "names = sorted(f['frames'].keys())\ng = f['frames'][names[-1]]\n"
      "for k, cols in (('id', 0), ('position', 3), ('radius', 0), ('velocity', 3), "
      "('angular_velocity', 3)):\n"
      "    dt = g[k].dtype\n    del g[k]\n"
      "    g.create_dataset(k, shape=(0, cols) if cols else (0,), dtype=dt)\n";
  v.push_back({.name = "ok_volume_empty_frame",
               .fixtures = {"tiny.h5"},
               .setup = edit("tiny.h5", empty_last),
               .args = "volume tiny.h5 --json -o s.h5",
               .exit_code = 0,
               .check = [](const std::string& dir, const RunResult& r) {
                 const auto doc = nlohmann::json::parse(r.out);
                 const auto& frames = doc.at("frames");
                 ASSERT_FALSE(frames.empty());
                 EXPECT_EQ(frames.back().at("tin_volume_m3").get<double>(), 0.0) << r.out;
                 EXPECT_TRUE(fs::exists(dir + "/s.h5"));
               }});
  v.push_back({.name = "ok_inspect_empty_frame",
               .fixtures = {"tiny.h5"},
               .setup = edit("tiny.h5", empty_last),
               .args = "inspect tiny.h5",
               .exit_code = 0,
               .check = [](const std::string&, const RunResult& r) {
                 EXPECT_NE(r.out.find("(empty)"), std::string::npos) << r.out;
               }});
  v.push_back({.name = "ok_optimize_surfaces_with_empty_frame",
               .fixtures = {"tiny.h5"},
               .setup =
                   [empty_last](const std::string& dir) {
                     h5py_edit(dir, "tiny.h5", empty_last);
                     const RunResult r = run_silosense(fmt::format(
                         "volume {} -o {}", quoted(dir + "/tiny.h5"), quoted(dir + "/s.h5")));
                     ASSERT_EQ(r.code, 0) << r.err;
                   },
               .args = "optimize s.h5 --validate none --sensors 1 -o l.json",
               .exit_code = 0});
  // A frame cut off mid-write at the end of a run (no datasets yet) is skipped.
  v.push_back({.name = "ok_inspect_last_frame_cut_off",
               .fixtures = {"tiny.h5"},
               .setup = edit("tiny.h5",
                             "names = sorted(f['frames'].keys())\ng = f['frames'][names[-1]]\n"
                             "del g['radius']\ndel g['velocity']\ndel g['angular_velocity']"),
               .args = "inspect --json tiny.h5",
               .exit_code = 0,
               .check = [](const std::string&, const RunResult& r) {
                 const auto doc = nlohmann::json::parse(r.out);
                 EXPECT_GT(doc.at("frame_count").get<int>(), 1);
               }});
}

// A full disk: exit 1 naming the file and the operation, no crash at exit, no half file.
void full_disk_cases(std::vector<Case>& v) {
  v.push_back(full_disk("loss_volume_full_disk", {"tiny.h5"}, "volume tiny.h5 -o s.h5", 40,
                        {"s.h5", "cannot write frame", "File too large"}, {"s.h5"}));
  v.push_back(full_disk("loss_volume_full_disk_at_once", {"tiny.h5"}, "volume tiny.h5 -o s.h5", 1,
                        {"s.h5", "cannot"}, {"s.h5"}));
  v.push_back(full_disk("loss_simulate_full_disk", {"tiny.toml"}, "simulate tiny.toml -o run.h5 -q",
                        64, {"run.h5", "cannot write", "File too large"}, {}));
  v.push_back(full_disk("loss_simulate_checkpoint_full_disk", {"tiny.toml"},
                        "simulate tiny.toml -o run.h5 -q --checkpoint-every 0.05", 64,
                        {"checkpoint", "run.h5 is unchanged"}, {"run.h5", "run.h5.ckpt.tmp"}));
  v.push_back(full_disk("loss_import_full_disk", {"dump.lammps"},
                        "import dump.lammps -o run.h5 -q --silo-diameter 1 --silo-height 1.5", 8,
                        {"run.h5", "cannot", "File too large"}, {"run.h5"}));
}

// Values the readers must keep accepting.
void good_cases(std::vector<Case>& v) {
  v.push_back({.name = "ok_inspect_run",
               .fixtures = {"tiny.h5"},
               .args = "inspect tiny.h5",
               .exit_code = 0});
  v.push_back({.name = "ok_inspect_surfaces",
               .fixtures = {"tiny.surfaces.h5"},
               .args = "inspect tiny.surfaces.h5",
               .exit_code = 0});
  v.push_back({.name = "ok_volume_writes_no_part_file",
               .fixtures = {"tiny.h5"},
               .args = "volume tiny.h5 -o s.h5",
               .exit_code = 0,
               .unchanged = {"tiny.h5"},
               .check = [](const std::string& dir, const RunResult&) {
                 EXPECT_TRUE(fs::exists(dir + "/s.h5"));
                 EXPECT_FALSE(fs::exists(dir + "/s.h5.part"));
               }});
  v.push_back({.name = "loss_volume_output_is_input",
               .fixtures = {"tiny.h5"},
               .args = "volume tiny.h5 -o tiny.h5",
               .exit_code = 2,
               .message = {"tiny.h5", "is also an input"},
               .unchanged = {"tiny.h5"}});
  // A good surface file is kept when volume fails part-way (here: a damaged frame).
  v.push_back({.name = "loss_volume_failure_keeps_old_output",
               .fixtures = {"tiny.h5", "tiny.surfaces.h5"},
               .setup = edit("tiny.h5",
                             "d = f['frames/000002/radius']\na = d[()]\na[0] = nan\n"
                             "d[...] = a"),
               .args = "volume tiny.h5 -o tiny.surfaces.h5",
               .exit_code = 2,
               .message = {"tiny.h5", "frame 000002", "'radius'"},
               .unchanged = {"tiny.surfaces.h5"}});
}

std::vector<Case> hdf5_cases() {
  std::vector<Case> v;
  snapshot_value_cases(v);
  old_format_cases(v);
  damaged_bytes_cases(v);
  surface_cases(v);
  empty_frame_cases(v);
  full_disk_cases(v);
  good_cases(v);
  return v;
}

}  // namespace

SILOSENSE_MATRIX(Hdf5, hdf5_cases());

// A run that `simulate` is still writing: inspect and volume read it at its last flushed frame
// (read-only, without HDF5's lock), again and again while frames are added.
TEST(Hdf5Live, InspectAndVolumeReadARunBeingWritten) {
  const std::string dir = fs::path(temp_path("x")).parent_path().string();
  copy_fixtures({"tiny.toml"}, dir);
  if (::testing::Test::HasFatalFailure()) return;
  // Slowed down to one thread so that the run is still going while it is read.
  const std::string run = dir + "/run.h5";
  fs::remove(run);
  const pid_t pid = fork();
  if (pid == 0) {
    freopen("/dev/null", "w", stdout);
    freopen("/dev/null", "w", stderr);
    execl(kSilosense, kSilosense, "simulate", (dir + "/tiny.toml").c_str(), "-o", run.c_str(), "-q",
          "--threads", "1", static_cast<char*>(nullptr));
    _exit(127);
  }
  ASSERT_GT(pid, 0);
  // The file the writer writes: run.h5.part, renamed to run.h5 at the end.
  const auto written = [&]() -> std::string {
    if (fs::exists(run)) return run;
    for (const auto& e : fs::directory_iterator(dir)) {
      const std::string n = e.path().filename().string();
      if (n == "run.h5.part") return e.path().string();
    }
    return "";
  };
  int reads = 0, most_frames = 0;
  bool exited = false;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while (std::chrono::steady_clock::now() < deadline) {
    int status = 0;
    if (waitpid(pid, &status, WNOHANG) == pid) {
      exited = true;
      break;
    }
    const std::string path = written();
    if (path.empty()) {
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
      continue;
    }
    const RunResult ins = run_silosense("inspect --json " + quoted(path));
    if (waitpid(pid, &status, WNOHANG) == pid) {
      exited = true;  // the file may have been renamed under the reader
      break;
    }
    ASSERT_EQ(ins.code, 0) << "inspect of a run being written:\n" << ins.err;
    const auto doc = nlohmann::json::parse(ins.out);
    const int frames = doc.at("frame_count").get<int>();
    EXPECT_GE(frames, most_frames) << "frames went missing";
    most_frames = std::max(most_frames, frames);
    if (frames > 0) {
      const RunResult vol = run_silosense("volume " + quoted(path));
      if (waitpid(pid, &status, WNOHANG) == pid) {
        exited = true;
        break;
      }
      EXPECT_EQ(vol.code, 0) << "volume of a run being written:\n" << vol.err;
    }
    ++reads;
    if (reads >= 3 && most_frames >= 2) break;
  }
  if (!exited) {
    kill(pid, SIGKILL);
    waitpid(pid, nullptr, 0);
  }
  EXPECT_GE(reads, 1) << "the run ended before it could be read while being written";
}

}  // namespace silosense::test
