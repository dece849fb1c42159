#pragma once
// The tiny two-member ensemble the runner and workflow tests run (seeds 3 and 4 of the small
// centre preset shrunk to 400 grains), and the comparison of two ensemble directories' members.
#include <cstring>
#include <string>
#include <vector>

#include "cli_run.h"
#include "silosense/io/ensemble_file.h"
#include "silosense/io/snapshot_file.h"
#include "silosense/surface/surface_file.h"

namespace silosense::test {

// The small centre preset shrunk to 400 grains in a 0.3 m silo with a short discharge.
inline std::string tiny_scenario() {
  std::string t =
      read_text(std::string(SILOSENSE_SOURCE_DIR) + "/data/scenarios/small_center.toml");
  for (auto [from, to] : {std::pair{"diameter = 0.6", "diameter = 0.3"},
                          {"height = 0.5", "height = 0.3"},
                          {"particles = 4000", "particles = 400"},
                          {"height = 0.40", "height = 0.16"},
                          {"size_x = 0.20", "size_x = 0.14"},
                          {"size_y = 0.20", "size_y = 0.14"},
                          {"max_time_s = 3.0", "max_time_s = 0.6"},
                          {"max_time_s = 12.0", "max_time_s = 1.5"}}) {
    const auto pos = t.find(from);
    EXPECT_NE(pos, std::string::npos) << from;
    if (pos != std::string::npos) t.replace(pos, std::string(from).size(), to);
  }
  return t;
}

inline std::string write_ensemble() {
  write_text(temp_path("tiny.toml"), tiny_scenario());
  const std::string path = temp_path("tiny_ensemble.toml");
  write_text(path, "name = \"tiny\"\nbase = \"tiny.toml\"\n[axes]\nseed = [3, 4]\n");
  return path;
}

template <class T>
bool same_bits(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0;
}

// The members' run and surface files of two ensemble directories hold the same datasets.
inline void expect_same_members(const std::string& dir_a, const std::string& dir_b) {
  const io::Ensemble a = io::read_ensemble_file(dir_a), b = io::read_ensemble_file(dir_b);
  ASSERT_EQ(a.members.size(), b.members.size());
  for (std::size_t m = 0; m < a.members.size(); ++m) {
    const auto& ma = a.members[m];
    EXPECT_EQ(ma.status, io::MemberStatus::kDone) << ma.name;
    const auto sa = surface::read_surface_file(a.path_of(ma.surface));
    const auto sb = surface::read_surface_file(b.path_of(b.members[m].surface));
    ASSERT_EQ(sa.size(), sb.size()) << ma.name;
    ASSERT_GT(sa.size(), 2u) << ma.name;
    for (std::size_t k = 0; k < sa.size(); ++k) {
      EXPECT_TRUE(same_bits(sa[k].height_m, sb[k].height_m)) << ma.name << " frame " << k;
      EXPECT_EQ(sa[k].time_s, sb[k].time_s) << ma.name << " frame " << k;
      EXPECT_EQ(sa[k].reference_volume_m3, sb[k].reference_volume_m3) << ma.name;
    }
    const io::SnapshotReader ra(a.path_of(ma.run)), rb(b.path_of(b.members[m].run));
    ASSERT_EQ(ra.frame_count(), rb.frame_count()) << ma.name;
    for (std::size_t k = 0; k < ra.frame_count(); ++k) {
      const auto fa = ra.frame(k), fb = rb.frame(k);
      EXPECT_EQ(fa.step, fb.step) << ma.name << " frame " << k;
      EXPECT_TRUE(same_bits(fa.position, fb.position)) << ma.name << " frame " << k;
      EXPECT_TRUE(same_bits(fa.velocity, fb.velocity)) << ma.name << " frame " << k;
    }
  }
}

}  // namespace silosense::test
