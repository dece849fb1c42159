// LAMMPS/LIGGGHTS text dumps: columns in any order, radius or diameter, frames across lines and
// files sorted by timestep, gzip, and errors that name file:line and the fix.
#include <fmt/core.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <zlib.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <numbers>

#include "silosense/io/errors.h"
#include "silosense/io/lammps_dump.h"
#include "silosense/io/snapshot_file.h"

namespace io = silosense::io;
using ::testing::HasSubstr;

namespace {

// A folder per test, so that ctest -j runs them side by side.
std::string temp_path(const std::string& name) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  auto dir = std::filesystem::temp_directory_path() / "silosense_dump_tests" /
             fmt::format("{}.{}", info->test_suite_name(), info->name());
  std::filesystem::create_directories(dir);
  return (dir / name).string();
}

struct Particle {
  std::int64_t id;
  io::Vec3 x;
  double r;
  io::Vec3 v;
  io::Vec3 w;
};

std::vector<Particle> particles(std::size_t n, double shift = 0.0) {
  std::vector<Particle> out;
  for (std::size_t i = 0; i < n; ++i) {
    const double d = static_cast<double>(i);
    out.push_back({static_cast<std::int64_t>(7 + 3 * i),
                   {0.1 * d + shift, -0.05 * d, 0.5 + 0.01 * d},
                   0.01 + 0.001 * d,
                   {d, -2.0 * d, 0.25},
                   {0.5, d, -d}});
  }
  return out;
}

// One dump frame with the given ATOMS columns, values written as LAMMPS does (%g-like).
std::string frame_text(std::int64_t timestep, const std::vector<std::string>& cols,
                       const std::vector<Particle>& ps) {
  std::string header;
  for (const auto& c : cols) header += " " + c;
  std::string out = fmt::format(
      "ITEM: TIMESTEP\n{}\nITEM: NUMBER OF ATOMS\n{}\nITEM: BOX BOUNDS ff ff ff\n-1 3\n-2 2\n0 "
      "4\nITEM: ATOMS{}\n",
      timestep, ps.size(), header);
  for (const auto& p : ps) {
    const std::map<std::string, double> value{{"id", static_cast<double>(p.id)},
                                              {"type", 1},
                                              {"x", p.x[0]},
                                              {"y", p.x[1]},
                                              {"z", p.x[2]},
                                              {"radius", p.r},
                                              {"diameter", 2 * p.r},
                                              {"vx", p.v[0]},
                                              {"vy", p.v[1]},
                                              {"vz", p.v[2]},
                                              {"omegax", p.w[0]},
                                              {"omegay", p.w[1]},
                                              {"omegaz", p.w[2]},
                                              {"fx", 9.0},
                                              {"density", 2500.0},
                                              {"xs", (p.x[0] + 1) / 4},
                                              {"ys", (p.x[1] + 2) / 4},
                                              {"zs", p.x[2] / 4}};
    std::string line;
    for (const auto& c : cols)
      line += fmt::format("{}{:.17g}", line.empty() ? "" : " ", value.at(c));
    out += line + "\n";
  }
  return out;
}

const std::vector<std::string> kStandard{"id", "type", "x",      "y",      "z",      "vx",
                                         "vy", "vz",   "omegax", "omegay", "omegaz", "radius"};

void write_file(const std::string& path, const std::string& text) {
  std::ofstream os(path, std::ios::binary | std::ios::trunc);
  os << text;
}

void write_gz(const std::string& path, const std::string& text) {
  gzFile f = gzopen(path.c_str(), "wb");
  ASSERT_NE(f, nullptr);
  ASSERT_EQ(gzwrite(f, text.data(), static_cast<unsigned>(text.size())),
            static_cast<int>(text.size()));
  gzclose(f);
}

void expect_matches(const io::DumpFrame& d, const std::vector<Particle>& ps, bool with_velocity) {
  ASSERT_EQ(d.size(), ps.size());
  for (std::size_t i = 0; i < ps.size(); ++i) {
    EXPECT_EQ(d.id[i], ps[i].id);
    for (std::size_t k = 0; k < 3; ++k) {
      EXPECT_DOUBLE_EQ(d.position[i][k], ps[i].x[k]);
      EXPECT_DOUBLE_EQ(d.velocity[i][k], with_velocity ? ps[i].v[k] : 0.0);
      EXPECT_DOUBLE_EQ(d.angular_velocity[i][k], with_velocity ? ps[i].w[k] : 0.0);
    }
    EXPECT_DOUBLE_EQ(d.radius[i], ps[i].r);
  }
}

// The InputError text of `f`, or "" when it does not throw one.
template <typename F>
std::string input_error(F&& f) {
  try {
    f();
  } catch (const io::InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(LammpsDump, ShuffledColumnsMapByName) {
  const auto ps = particles(5);
  const std::vector<std::string> cols{"omegay", "radius", "vz", "z", "fx",     "id", "omegax",
                                      "x",      "type",   "vx", "y", "omegaz", "vy"};
  const auto path = temp_path("shuffled.dump");
  write_file(path, frame_text(1000, cols, ps));
  io::LammpsDumpReader reader({path});
  ASSERT_EQ(reader.frame_count(), 1u);
  EXPECT_EQ(reader.frames()[0].timestep, 1000);
  EXPECT_EQ(reader.frames()[0].columns, cols);
  EXPECT_DOUBLE_EQ(reader.frames()[0].box[1], 3.0);
  expect_matches(reader.read(0), ps, true);
}

TEST(LammpsDump, DiameterColumnGivesHalfAsRadiusAndMissingVelocitiesAreZero) {
  const auto ps = particles(4);
  const auto path = temp_path("diameter.dump");
  write_file(path, frame_text(0, {"id", "x", "y", "z", "diameter"}, ps));
  io::LammpsDumpReader reader({path});
  expect_matches(reader.read(0), ps, false);
}

TEST(LammpsDump, ScaledPositionsUseTheBox) {
  const auto ps = particles(3);
  const auto path = temp_path("scaled.dump");
  write_file(path, frame_text(0, {"id", "type", "xs", "ys", "zs", "radius"}, ps));
  io::LammpsDumpReader reader({path});
  const auto d = reader.read(0);
  for (std::size_t i = 0; i < ps.size(); ++i)
    for (std::size_t k = 0; k < 3; ++k) EXPECT_NEAR(d.position[i][k], ps[i].x[k], 1e-12);
}

TEST(LammpsDump, SeveralTimestepsInOneFileComeOutSorted) {
  const auto path = temp_path("three.dump");
  // Out of order on purpose; each frame has its own particle count to tell them apart.
  write_file(path, frame_text(200, kStandard, particles(3)) +
                       frame_text(0, kStandard, particles(5)) + "\n" +
                       frame_text(100, kStandard, particles(4)));
  io::LammpsDumpReader reader({path});
  ASSERT_EQ(reader.frame_count(), 3u);
  const std::int64_t steps[] = {0, 100, 200};
  const std::size_t counts[] = {5, 4, 3};
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(reader.frames()[i].timestep, steps[i]);
    expect_matches(reader.read(i), particles(counts[i]), true);
  }
  // Reading backwards seeks backwards.
  expect_matches(reader.read(0), particles(5), true);
  EXPECT_TRUE(reader.notes().empty());
}

TEST(LammpsDump, FramesAcrossFilesAreSortedAndARepeatedTimestepKeepsTheFirst) {
  const auto a = temp_path("dump.2000"), b = temp_path("dump.500");
  // A restart: b's last timestep (1000) is written again as a's first.
  write_file(a, frame_text(1000, kStandard, particles(2, 9.0)) +
                    frame_text(2000, kStandard, particles(2)));
  write_file(
      b, frame_text(500, kStandard, particles(3)) + frame_text(1000, kStandard, particles(3, 1.0)));
  io::LammpsDumpReader reader({b, a});
  ASSERT_EQ(reader.frame_count(), 3u);
  EXPECT_EQ(reader.frames()[0].timestep, 500);
  EXPECT_EQ(reader.frames()[1].timestep, 1000);
  EXPECT_EQ(reader.frames()[2].timestep, 2000);
  expect_matches(reader.read(1), particles(3, 1.0), true);  // from b, named first
  ASSERT_EQ(reader.notes().size(), 1u);
  EXPECT_THAT(reader.notes()[0], HasSubstr(a + ":1: timestep 1000 also at " + b + ":"));
}

TEST(LammpsDump, GzipDumpReadsLikeThePlainOne) {
  const std::string text = frame_text(10, kStandard, particles(6)) +
                           frame_text(30, kStandard, particles(2)) +
                           frame_text(20, kStandard, particles(4));
  const auto gz = temp_path("run.dump.gz");
  write_gz(gz, text);
  io::LammpsDumpReader reader({gz});
  ASSERT_EQ(reader.frame_count(), 3u);
  expect_matches(reader.read(2), particles(2), true);
  expect_matches(reader.read(0), particles(6), true);
  expect_matches(reader.read(1), particles(4), true);
}

TEST(LammpsDump, TimeItemAndLinesLongerThanTheReadBuffer) {
  std::vector<std::string> cols = kStandard;
  for (int k = 0; k < 40000; ++k) cols.push_back("fx");  // 80 kB per atom line
  const auto path = temp_path("wide.dump");
  write_file(path, "ITEM: UNITS\nsi\nITEM: TIME\n0.25\n" + frame_text(50, cols, particles(2)));
  io::LammpsDumpReader reader({path});
  ASSERT_EQ(reader.frame_count(), 1u);
  ASSERT_TRUE(reader.frames()[0].time_s.has_value());
  EXPECT_DOUBLE_EQ(*reader.frames()[0].time_s, 0.25);
  expect_matches(reader.read(0), particles(2), true);
}

TEST(LammpsDump, MissingRadiusColumnNamesTheHeaderLineAndTheFix) {
  const auto path = temp_path("noradius.dump");
  write_file(path, frame_text(0, {"id", "type", "x", "y", "z"}, particles(2)));
  const auto msg = input_error([&] { io::LammpsDumpReader r({path}); });
  EXPECT_THAT(msg, HasSubstr(path + ":9: the ATOMS header has no 'radius' or 'diameter'"));
  EXPECT_THAT(msg, HasSubstr("dump d all custom"));
}

TEST(LammpsDump, OnlySomeVelocityColumnsIsAnError) {
  const auto path = temp_path("vxvy.dump");
  write_file(path, frame_text(0, {"id", "x", "y", "z", "vx", "vy", "radius"}, particles(2)));
  EXPECT_THAT(input_error([&] { io::LammpsDumpReader r({path}); }),
              HasSubstr(path + ":9: the ATOMS header has only some of vx vy vz"));
}

TEST(LammpsDump, TooFewAtomLinesForTheAnnouncedCount) {
  std::string text =
      frame_text(0, kStandard, particles(3)) + frame_text(5, kStandard, particles(2));
  text.replace(text.find("ITEM: NUMBER OF ATOMS\n3"), 23, "ITEM: NUMBER OF ATOMS\n4");
  const auto path = temp_path("fewer.dump");
  write_file(path, text);
  const auto msg = input_error([&] { io::LammpsDumpReader r({path}); });
  // Lines 10-12 are the 3 atoms; line 13 starts the next frame.
  EXPECT_THAT(msg, HasSubstr(path + ":13: 'ITEM: TIMESTEP' inside the atom block of timestep "
                                    "0: NUMBER OF ATOMS (line 4) says 4 but only 3 atom lines"));
}

TEST(LammpsDump, MoreAtomLinesThanTheAnnouncedCount) {
  std::string text = frame_text(0, kStandard, particles(3));
  text.replace(text.find("ITEM: NUMBER OF ATOMS\n3"), 23, "ITEM: NUMBER OF ATOMS\n2");
  const auto path = temp_path("more.dump");
  write_file(path, text);
  EXPECT_THAT(input_error([&] { io::LammpsDumpReader r({path}); }),
              HasSubstr(path + ":12: found '13 1 0.2"));
  EXPECT_THAT(input_error([&] { io::LammpsDumpReader r({path}); }),
              HasSubstr("has more atom lines than the 2 its NUMBER OF ATOMS announces"));
}

TEST(LammpsDump, NonNumericValueNamesLineAndColumn) {
  std::string text = frame_text(0, kStandard, particles(3));
  const auto at = text.find("\n10 1 ");  // the atom with id 10, the second atom, line 11
  ASSERT_NE(at, std::string::npos);
  const auto z = text.find(' ', text.find(' ', text.find(' ', at + 4) + 1) + 1);  // before z
  text.replace(z + 1, text.find(' ', z + 1) - z - 1, "0.5x");
  const auto path = temp_path("nan.dump");
  write_file(path, text);
  io::LammpsDumpReader reader({path});  // the scan does not parse values
  EXPECT_THAT(input_error([&] { reader.read(0); }),
              HasSubstr(path + ":11: column 'z' is '0.5x', not a number"));
}

TEST(LammpsDump, ShortLineNonPositiveRadiusAndRepeatedIdAreReportedTogether) {
  auto ps = particles(4);
  ps[1].r = -0.01;
  ps[3].id = ps[0].id;
  std::string text = frame_text(0, kStandard, ps);
  const auto third = text.find("\n13 1 ");
  text.erase(text.find(' ', third + 1), text.find('\n', third + 1) - text.find(' ', third + 1));
  const auto path = temp_path("bad_values.dump");
  write_file(path, text);
  io::LammpsDumpReader reader({path});
  const auto msg = input_error([&] { reader.read(0); });
  EXPECT_THAT(msg, HasSubstr(path + ":11: radius -0.01 is not positive"));
  EXPECT_THAT(msg, HasSubstr(path + ":12: 1 values, but the ATOMS header (line 9) names 12"));
  // The repeated id is checked once every line parses; fix the lines, then it shows.
  ps[1].r = 0.01;
  write_file(path, frame_text(0, kStandard, ps));
  io::LammpsDumpReader fixed({path});
  EXPECT_THAT(input_error([&] { fixed.read(0); }),
              HasSubstr(path + ":1: id 7 occurs twice in timestep 0"));
}

TEST(LammpsDump, TruncatedDumpIsAnErrorUnlessAllowed) {
  const std::string whole =
      frame_text(0, kStandard, particles(3)) + frame_text(100, kStandard, particles(5));
  const auto path = temp_path("killed.dump");
  // Drop the last two of the 5 atom lines of timestep 100 (lines 22-26).
  write_file(path, whole.substr(0, whole.rfind('\n', whole.rfind('\n', whole.size() - 2) - 1)));
  const auto msg = input_error([&] { io::LammpsDumpReader r({path}); });
  EXPECT_THAT(msg, HasSubstr(path + ":13: the dump ends inside the frame of timestep 100"));
  EXPECT_THAT(msg, HasSubstr("announces 5 atoms, the file ends after 3"));
  EXPECT_THAT(msg, HasSubstr("--allow-truncated"));

  io::LammpsDumpReader reader({path}, io::DumpReadOptions{true});
  ASSERT_EQ(reader.frame_count(), 1u);
  ASSERT_EQ(reader.notes().size(), 1u);
  EXPECT_THAT(reader.notes()[0], HasSubstr("dropped the incomplete frame (timestep 100)"));

  write_file(path, frame_text(0, kStandard, particles(3)) + "ITEM: TIMESTEP\n100\n");
  EXPECT_THAT(input_error([&] { io::LammpsDumpReader r({path}); }),
              HasSubstr(path + ":13: the dump ends inside the frame of timestep 100 (no ITEM: "
                               "ATOMS block)"));
}

TEST(LammpsDump, CutGzipStreamIsReported) {
  std::string text;
  for (int k = 0; k < 20; ++k) text += frame_text(k, kStandard, particles(50));
  const auto gz = temp_path("cut.dump.gz");
  write_gz(gz, text);
  std::filesystem::resize_file(gz, std::filesystem::file_size(gz) / 2);
  const auto msg = input_error([&] { io::LammpsDumpReader r({gz}); });
  EXPECT_THAT(msg, HasSubstr(gz + ":"));
  EXPECT_THAT(msg, testing::AnyOf(HasSubstr("gzip data is damaged or cut off"),
                                  HasSubstr("the dump ends inside the frame")));
}

TEST(LammpsDump, MissingEmptyAndForeignFilesAreAllReportedTogether) {
  const auto empty = temp_path("empty.dump"), csv = temp_path("table.csv");
  write_file(empty, "");
  write_file(csv, "id,x,y,z\n1,2,3,4\n");
  const auto missing = temp_path("nope.dump");
  const auto msg = input_error([&] { io::LammpsDumpReader r({missing, empty, csv}); });
  EXPECT_THAT(msg, HasSubstr(missing + ": cannot open the dump"));
  EXPECT_THAT(msg, HasSubstr(empty + ": the file is empty"));
  EXPECT_THAT(msg, HasSubstr(csv + ":1: expected an 'ITEM:' line, found 'id,x,y,z'"));
  EXPECT_THAT(input_error([] { io::LammpsDumpReader r({}); }), HasSubstr("no dump files"));
}

TEST(LammpsDumpImport, WritesShiftedFramesSiloHistoryAndDischargedMass) {
  const auto dump = temp_path("discharge.dump");
  std::vector<std::string> cols = kStandard;
  cols.push_back("density");
  // Filling to 5 particles, then 2 leave (deleted, as LIGGGHTS does at the outlet).
  write_file(dump, frame_text(0, cols, particles(3)) + frame_text(1000, cols, particles(5)) +
                       frame_text(2000, cols, particles(3)));
  io::RunInfo info;
  info.scenario_name = "peer";
  info.silo = io::SiloGeometry{0.18, 1.0, 0.0, {}};  // small on purpose: one lies outside
  io::DumpImportOptions options;
  options.timestep_s = 1e-5;
  options.shift_m = {-0.1, 0.2, -0.5};
  std::size_t progress_calls = 0;
  options.progress = [&](std::size_t done, std::size_t total) {
    EXPECT_EQ(total, 3u);
    EXPECT_EQ(done, ++progress_calls);
  };
  const auto out = temp_path("run.h5");
  const auto s = io::import_lammps_dumps({dump}, out, info, options);
  EXPECT_EQ(progress_calls, 3u);
  EXPECT_EQ(s.frame_count, 3u);
  EXPECT_EQ(s.first_timestep, 0);
  EXPECT_EQ(s.last_timestep, 2000);
  EXPECT_TRUE(s.has_mass);
  EXPECT_EQ(s.first_frame_outside_wall, 1u);  // particle 0, shifted to r = 0.224 m

  io::SnapshotReader reader(out);
  ASSERT_TRUE(reader.info().silo.has_value());
  EXPECT_DOUBLE_EQ(reader.info().silo->radius_m, 0.18);
  EXPECT_EQ(reader.info().scenario_name, "peer");
  ASSERT_EQ(reader.frame_count(), 3u);
  auto sphere_mass = [](double r) { return 2500.0 * 4.0 / 3.0 * std::numbers::pi * r * r * r; };
  double lost = 0.0;
  for (std::size_t i = 3; i < 5; ++i) lost += sphere_mass(particles(5)[i].r);
  const double expected_discharged[] = {0.0, 0.0, lost};
  for (std::size_t f = 0; f < 3; ++f) {
    const auto fr = reader.frame(f);
    EXPECT_DOUBLE_EQ(fr.time_s, 1e-5 * 1000.0 * static_cast<double>(f));
    EXPECT_EQ(fr.step, 1000 * static_cast<std::int64_t>(f));
    EXPECT_NEAR(fr.discharged_mass_kg, expected_discharged[f], 1e-15);
    const auto ps = particles(fr.size());
    for (std::size_t i = 0; i < fr.size(); ++i) {
      EXPECT_DOUBLE_EQ(fr.position[i][0], ps[i].x[0] - 0.1);
      EXPECT_DOUBLE_EQ(fr.position[i][1], ps[i].x[1] + 0.2);
      EXPECT_DOUBLE_EQ(fr.position[i][2], ps[i].x[2] - 0.5);
      EXPECT_DOUBLE_EQ(fr.velocity[i][1], ps[i].v[1]);
    }
  }
  const auto h = reader.history();
  ASSERT_EQ(h.size(), 3u);
  EXPECT_EQ(h[1].particles_inside, 5);
  EXPECT_DOUBLE_EQ(h[2].time_s, 0.02);
  double mass = 0.0, ke = 0.0;
  for (const auto& p : particles(3)) {
    const double m = sphere_mass(p.r);
    mass += m;
    ke += 0.5 * m * (p.v[0] * p.v[0] + p.v[1] * p.v[1] + p.v[2] * p.v[2]) +
          0.5 * 0.4 * m * p.r * p.r * (p.w[0] * p.w[0] + p.w[1] * p.w[1] + p.w[2] * p.w[2]);
  }
  EXPECT_NEAR(h[2].mass_inside_kg, mass, 1e-15);
  EXPECT_NEAR(h[2].kinetic_energy_j, ke, 1e-12 * ke);
  EXPECT_TRUE(std::isnan(h[2].mechanical_ratio));  // a dump does not carry it
}

TEST(LammpsDumpImport, TimeFromTheTimeItemOrTheTimestepAndFailureLeavesNoFile) {
  const auto dump = temp_path("timed.dump");
  write_file(dump, "ITEM: TIME\n0.125\n" + frame_text(40, kStandard, particles(2)) +
                       frame_text(80, kStandard, particles(2)));
  const auto out = temp_path("timed.h5");
  io::import_lammps_dumps({dump}, out, {}, {});
  io::SnapshotReader reader(out);
  EXPECT_DOUBLE_EQ(reader.frames()[0].time_s, 0.125);  // ITEM: TIME
  EXPECT_DOUBLE_EQ(reader.frames()[1].time_s, 80.0);   // timestep x 1 s
  EXPECT_DOUBLE_EQ(reader.frame(0).discharged_mass_kg, 0.0);

  // The second frame is bad: the file must not pass for a complete run.
  std::string text =
      frame_text(0, kStandard, particles(2)) + frame_text(10, kStandard, particles(2));
  text.replace(text.rfind("0.25"), 4, "abc");
  write_file(dump, text);
  const auto bad_out = temp_path("bad.h5");
  EXPECT_THAT(input_error([&] { io::import_lammps_dumps({dump}, bad_out, {}, {}); }),
              HasSubstr(dump + ":22: column 'vz' is 'abc'"));
  EXPECT_FALSE(std::filesystem::exists(bad_out));
  EXPECT_FALSE(std::filesystem::exists(io::xdmf_path_for(bad_out)));
}

TEST(LammpsDumpImport, EmptyLastFrameOfADischarge) {
  const auto dump = temp_path("emptied.dump");
  std::vector<std::string> cols = kStandard;
  cols.push_back("density");
  write_file(dump, frame_text(0, cols, particles(3)) + frame_text(10, cols, {}));
  const auto out = temp_path("emptied.h5");
  const auto s = io::import_lammps_dumps({dump}, out, {}, {});
  EXPECT_EQ(s.last_particle_count, 0u);
  io::SnapshotReader reader(out);
  ASSERT_EQ(reader.frame_count(), 2u);
  EXPECT_EQ(reader.frame(1).size(), 0u);
  double all = 0.0;
  for (const auto& p : particles(3)) all += 2500.0 * 4.0 / 3.0 * std::numbers::pi * p.r * p.r * p.r;
  EXPECT_NEAR(reader.frames()[1].discharged_mass_kg, all, 1e-15);
  EXPECT_DOUBLE_EQ(reader.history()[1].mass_inside_kg, 0.0);
}

// A damaged header or value is refused where it is, before anything is allocated for the frame.
TEST(LammpsDump, HugeCountsBoxesAndValuesAreRefusedWithTheLine) {
  const auto path = temp_path("bounds.dump");
  auto error_with = [&](const std::string& text) {
    write_file(path, text);
    return input_error([&] {
      io::LammpsDumpReader reader({path});
      for (std::size_t i = 0; i < reader.frame_count(); ++i) reader.read(i);
    });
  };
  const std::string good = frame_text(0, kStandard, particles(2));
  auto with = [&](const std::string& from, const std::string& to) {
    std::string t = good;
    t.replace(t.find(from), from.size(), to);
    return t;
  };
  EXPECT_THAT(error_with(with("ATOMS\n2\n", "ATOMS\n1000000000000\n")),
              HasSubstr("bounds.dump:4: NUMBER OF ATOMS 1000000000000 is more than the 50000000"));
  EXPECT_THAT(error_with(with("-1 3\n", "nan 3\n")),
              HasSubstr("bounds.dump:6: BOX BOUNDS line 'nan 3': bounds must be finite"));
  EXPECT_THAT(error_with(with("-2 2\n", "-2 inf\n")), HasSubstr("bounds.dump:7: BOX BOUNDS"));
  EXPECT_THAT(error_with(with("0 4\n", "4 0\n")), HasSubstr("lo <= hi"));
  EXPECT_THAT(error_with(with("0 4\n", "0 1e7\n")), HasSubstr("within 1e+06 m"));
  // Atom values far beyond any silo: damaged, or not SI units.
  const std::string first_x = fmt::format(" {:.17g} ", particles(2)[0].x[0]);
  std::string far = good;
  const auto atoms = far.find("ITEM: ATOMS");
  far.replace(far.find(first_x, atoms), first_x.size(), " 2e6 ");
  EXPECT_THAT(error_with(far), HasSubstr("column 'x' is 2e+06, more than 1e+06 m"));
  EXPECT_THAT(error_with("ITEM: TIMESTEP\n" + std::string((std::size_t{16} << 20) + 2, '1')),
              HasSubstr("bounds.dump:2: the line is longer than 16 MiB"));
  // At the bounds the frame reads.
  write_file(path, with("0 4\n", "-1e6 1e6\n"));
  EXPECT_EQ(io::LammpsDumpReader({path}).read(0).size(), 2u);
}
