// Checkpoint files: named entries round-trip with the writer's tool version, and a checkpoint this
// build cannot continue from is an InputError naming the file, what is wrong and the fix. An
// older format version is written here through the HDF5 C API, as an older silosense would have
// left it, and must be refused before any entry is read.
#include <fmt/core.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <hdf5.h>

#include <filesystem>
#include <functional>

#include "silosense/io/checkpoint_file.h"
#include "silosense/io/errors.h"
#include "silosense/io/version.h"

namespace io = silosense::io;
using ::testing::HasSubstr;

namespace {

std::string temp_path(const std::string& name) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  auto dir = std::filesystem::temp_directory_path() / "silosense_checkpoint_tests" / info->name();
  std::filesystem::create_directories(dir);
  return (dir / name).string();
}

io::Checkpoint sample() {
  io::Checkpoint c;
  c.put_int("engine.clock.step", 42);
  c.put_real("silo.discharge.next_frame_time_s", 0.25);
  c.put("engine.particles.position", std::vector<double>{0.0, 0.1, 0.2});
  c.put("run.scenario_name", std::string("tiny"));
  return c;
}

// Overwrites the root attribute "version" with `version`.
void set_version(const std::string& path, std::int64_t version) {
  const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  ASSERT_GE(file, 0);
  const hid_t attr = H5Aopen(file, "version", H5P_DEFAULT);
  ASSERT_GE(attr, 0);
  EXPECT_GE(H5Awrite(attr, H5T_NATIVE_INT64, &version), 0);
  H5Aclose(attr);
  H5Fclose(file);
}

std::string read_error(const std::string& path) {
  try {
    io::read_checkpoint(path);
  } catch (const io::InputError& e) {
    return e.what();
  }
  return "";
}

TEST(CheckpointFile, NamedEntriesRoundTripWithTheToolVersion) {
  const auto path = temp_path("run.ckpt");
  io::write_checkpoint(path, sample());
  const auto c = io::read_checkpoint(path);
  EXPECT_EQ(c.source, path);
  EXPECT_EQ(c.tool_version, io::version_string());
  EXPECT_EQ(c.integer("engine.clock.step"), 42);
  EXPECT_EQ(c.real("silo.discharge.next_frame_time_s"), 0.25);
  EXPECT_EQ(c.reals_of("engine.particles.position", 3)[2], 0.2);
  EXPECT_EQ(c.text("run.scenario_name"), "tiny");
}

TEST(CheckpointFile, OlderFormatVersionNamesBothVersionsAndTheFix) {
  const auto path = temp_path("old.ckpt");
  io::write_checkpoint(path, sample());
  set_version(path, io::kCheckpointVersion - 1);
  const std::string what = read_error(path);
  EXPECT_THAT(what, HasSubstr(path));
  EXPECT_THAT(what, HasSubstr(fmt::format("format version {}", io::kCheckpointVersion - 1)));
  EXPECT_THAT(what, HasSubstr(fmt::format("reads format version {}", io::kCheckpointVersion)));
  EXPECT_THAT(what, HasSubstr("without --resume"));
  EXPECT_THAT(what, HasSubstr(io::version_string()));
}

void expect_names_missing(const std::function<void()>& read, const std::string& key) {
  try {
    read();
    FAIL() << key << " was found after it was removed";
  } catch (const io::InputError& e) {
    const std::string what = e.what();
    EXPECT_THAT(what, HasSubstr("run.ckpt"));
    EXPECT_THAT(what, HasSubstr("\"" + key + "\""));
    EXPECT_THAT(what, HasSubstr("without --resume"));
    EXPECT_THAT(what, HasSubstr("silosense 0.0.9"));  // the silosense that wrote it
  }
}

TEST(CheckpointFile, MissingEntryNamesTheFileTheKeyAndTheFix) {
  io::Checkpoint c = sample();
  c.source = "run.ckpt";
  c.tool_version = "silosense 0.0.9";
  c.ints.erase("engine.clock.step");
  c.reals.erase("silo.discharge.next_frame_time_s");
  c.texts.erase("run.scenario_name");
  expect_names_missing([&] { c.integer("engine.clock.step"); }, "engine.clock.step");
  expect_names_missing([&] { c.real("silo.discharge.next_frame_time_s"); },
                       "silo.discharge.next_frame_time_s");
  expect_names_missing([&] { c.text("run.scenario_name"); }, "run.scenario_name");
}

TEST(CheckpointFile, WrongLengthNamesTheKey) {
  io::Checkpoint c = sample();
  c.source = "run.ckpt";
  try {
    c.reals_of("engine.particles.position", 6);
    FAIL() << "a short array must be rejected";
  } catch (const io::InputError& e) {
    EXPECT_THAT(std::string(e.what()), HasSubstr("engine.particles.position"));
    EXPECT_THAT(std::string(e.what()), HasSubstr("3 values where 6 belong"));
  }
}

}  // namespace
