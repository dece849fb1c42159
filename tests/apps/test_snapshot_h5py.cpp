// An outside reader sees what docs/formats.md says: Debian's python3 with h5py opens a file
// that 'silosense import' wrote from LIGGGHTS dumps and checks the layout, the values against
// its own reading of the dumps, the XDMF sidecar (well-formed, every DataItem an existing
// dataset of the stated shape) and 'silosense inspect --json' (valid JSON, same numbers).
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <zlib.h>

#include <string_view>

#include "cli_run.h"

using namespace silosense::test;

TEST(SnapshotH5py, ImportedRunHasTheDocumentedLayout) {
  ASSERT_FALSE(std::string_view(SILOSENSE_PYTHON).empty())
      << "/usr/bin/python3 not found: install python3-h5py (scripts/install-deps.sh)";
  const auto plain = temp_path("post_dump.0"), gz = temp_path("post_dump.1.gz");
  write_text(plain,
             liggghts_frame(0, 40, 0.7, -0.2, 0.1) + liggghts_frame(20000, 40, 0.7, -0.2, 0.1));
  {
    gzFile f = gzopen(gz.c_str(), "wb");
    ASSERT_NE(f, nullptr);
    const std::string text = liggghts_frame(40000, 17, 0.7, -0.2, 0.1);
    gzwrite(f, text.data(), static_cast<unsigned>(text.size()));
    gzclose(f);
  }
  const auto h5 = temp_path("run.h5"), json = temp_path("inspect.json");
  const auto imp = run_silosense(
      fmt::format("import {} {} -o {} --silo-diameter 1 --silo-height 1.5 --silo-axis 0.7,-0.2 "
                  "--floor-z 0.1 --timestep-s 2e-6",
                  quoted(plain), quoted(gz), quoted(h5)));
  ASSERT_EQ(imp.code, 0) << imp.err;
  const auto ins = run_silosense("inspect --json " + quoted(h5));
  ASSERT_EQ(ins.code, 0) << ins.err;
  write_text(json, ins.out);

  const auto check =
      run_command(SILOSENSE_PYTHON,
                  fmt::format("{} --h5 {} --json {} --shift=-0.7,0.2,-0.1 --timestep-s 2e-6 {} {}",
                              quoted(SILOSENSE_SOURCE_DIR "/tests/apps/check_snapshot_layout.py"),
                              quoted(h5), quoted(json), quoted(plain), quoted(gz)));
  EXPECT_EQ(check.code, 0) << check.out << check.err;
  EXPECT_THAT(check.out, ::testing::HasSubstr("layout ok: 3 frames"));
}
