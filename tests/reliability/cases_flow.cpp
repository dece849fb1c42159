// Flow diagnostics (silosense flow, docs/flow.md): a good run works; a run file without wall
// contacts works without --stress and is refused with it; damaged wall contacts, frames past the
// end, a surface file and options out of range are refused (exit 2) naming what and the fix.
#include <filesystem>

#include "matrix.h"

namespace silosense::test {
namespace {

namespace fs = std::filesystem;

// Runs a python3 + h5py program in `dir` on `file` (opened read-write as `f`).
std::function<void(const std::string&)> h5py(const std::string& file, const std::string& body) {
  return [file, body](const std::string& dir) {
    ASSERT_FALSE(std::string_view(SILOSENSE_PYTHON).empty()) << "python3-h5py is needed";
    const std::string script = (fs::path(dir) / "edit_flow.py").string();
    put_text(script, "import h5py, numpy as np\nf = h5py.File('" + file + "', 'r+')\n" + body +
                         "\nf.close()\n");
    const std::string cmd =
        fmt::format("cd {} && {} edit_flow.py 2>&1", quoted(dir), SILOSENSE_PYTHON);
    const int status = std::system(cmd.c_str());
    ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << "h5py edit failed:\n" << body;
    fs::remove(script);
  };
}

// tiny.h5 as a version 2 file: no wall contacts.
const char* kAsVersion2 =
    "for k in f['frames']:\n"
    "    del f['frames'][k]['wall_contacts']\n"
    "f.attrs['version'] = np.int64(2)";

std::vector<Case> flow_cases() {
  std::vector<Case> v;
  v.push_back(
      {.name = "ok_flow_tiny_run",
       .fixtures = {"tiny.h5"},
       .args = "flow tiny.h5 -o out --stress",
       .exit_code = 0,
       .unchanged = {"tiny.h5"},
       .check = [](const std::string& dir, const RunResult&) {
         const std::string j = file_text(dir + "/out/flow.json");
         for (const char* key : {"\"mass_flow_index\"", "\"pattern\"", "\"janssen\"",
                                 "\"beverloo_kg_s\"", "\"wall_contacts\": true"})
           EXPECT_NE(j.find(key), std::string::npos) << key;
         for (const char* csv : {"profiles.csv", "section.csv", "stagnant.csv", "wall_stress.csv"})
           EXPECT_TRUE(fs::exists(dir + "/out/" + csv)) << csv;
       }});
  v.push_back({.name = "strict_flow_stress_without_wall_contacts",
               .fixtures = {"tiny.h5"},
               .setup = h5py("tiny.h5", kAsVersion2),
               .args = "flow tiny.h5 -o out --stress",
               .exit_code = 2,
               .message = {"tiny.h5", "frame 000000 has no wall contacts", "version 2",
                           "rerun the scenario", "leave out --stress"},
               .absent = {"out/flow.json"}});
  v.push_back({.name = "ok_flow_without_wall_contacts",
               .fixtures = {"tiny.h5"},
               .setup = h5py("tiny.h5", kAsVersion2),
               .args = "flow tiny.h5 -o out",
               .exit_code = 0,
               .absent = {"out/wall_stress.csv"},
               .check = [](const std::string& dir, const RunResult& r) {
                 EXPECT_NE(r.out.find("wall stresses: not available"), std::string::npos) << r.out;
                 const std::string j = file_text(dir + "/out/flow.json");
                 EXPECT_NE(j.find("\"wall_contacts\": false"), std::string::npos);
               }});
  v.push_back({.name = "strict_flow_wall_index_out_of_range",
               .fixtures = {"tiny.h5"},
               .setup = h5py("tiny.h5", "f['frames/000000/wall_contacts/wall'][0] = 99"),
               .args = "flow tiny.h5 -o out",
               .exit_code = 2,
               .message = {"tiny.h5", "frame 000000: wall_contacts", "names wall 99", "damaged"}});
  v.push_back({.name = "strict_flow_wall_force_nan",
               .fixtures = {"tiny.h5"},
               .setup = h5py("tiny.h5", "f['frames/000000/wall_contacts/split'][0, 0] = np.nan"),
               .args = "flow tiny.h5 -o out",
               .exit_code = 2,
               .message = {"tiny.h5", "wall_contacts", "non-finite", "'split'", "damaged"}});
  v.push_back({.name = "strict_flow_wall_contacts_wrong_shape",
               .fixtures = {"tiny.h5"},
               .setup = h5py("tiny.h5",
                             "g = f['frames/000000/wall_contacts']\n"
                             "del g['point']\n"
                             "g['point'] = np.zeros((1, 2))"),
               .args = "flow tiny.h5 -o out",
               .exit_code = 2,
               .message = {"tiny.h5", "dataset 'point' is 1x2", "damaged"}});
  v.push_back({.name = "strict_flow_frames_past_the_end",
               .fixtures = {"tiny.h5"},
               .args = "flow tiny.h5 -o out --frames 999",
               .exit_code = 2,
               .message = {"--frames 999", "tiny.h5 has frames 0 to"}});
  v.push_back({.name = "strict_flow_surface_file",
               .fixtures = {"tiny.surfaces.h5"},
               .args = "flow tiny.surfaces.h5 -o out",
               .exit_code = 2,
               .message = {"tiny.surfaces.h5", "not a silosense snapshot file"}});
  v.push_back({.name = "strict_flow_heights_out_of_range",
               .fixtures = {"tiny.h5"},
               .args = "flow tiny.h5 -o out --heights 0.5 1.5",
               .exit_code = 2,
               .message = {"--heights 1.5", "fraction of the bed height"}});
  return v;
}

}  // namespace

SILOSENSE_MATRIX(Flow, flow_cases());

}  // namespace silosense::test
