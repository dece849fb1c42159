// [triaxial] scenario reading: defaults are the thesis' test, and bad input names key and fix.
#include <gtest/gtest.h>

#include <string>

#include "preset_text.h"
#include "silosense/io/errors.h"
#include "silosense/scenario/triaxial.h"

namespace silosense::scenario {
using namespace silosense::dem;
namespace {

constexpr const char* kMaterials = R"(
[material.pe]
density = 820.0
kn = 1.0e8
ks = 1.0e8
friction = 0.5
[material.platen]
density = 7850.0
kn = 1.0e8
ks = 1.0e8
)";

TEST(TriaxialSpec, DefaultsAreTheThesisTest) {
  const auto s = parse_triaxial_scenario(
      std::string(kMaterials) + "[triaxial]\nmaterial = \"pe\"\nwall_material = \"platen\"\n",
      "t.toml");
  EXPECT_EQ(s.sample.height_m, 4.0);
  EXPECT_EQ(s.sample.diameter_m, 2.0);
  EXPECT_EQ(s.sample.particles, 8615);
  EXPECT_EQ(s.sample.radius_min_m, 0.035);
  EXPECT_EQ(s.sample.radius_max_m, 0.07);
  EXPECT_EQ(s.sample.porosity, 0.40);
  EXPECT_EQ(s.loading.confining_stress_pa, 1.0e6);
  EXPECT_EQ(s.loading.stress_tolerance, 0.005);
  EXPECT_FALSE(s.loading.consolidation_friction.has_value());
}

TEST(TriaxialSpec, BadInputNamesEveryProblem) {
  const std::string text = std::string(kMaterials) +
                           "[run]\ncontact_model = \"hertz_mindlin\"\n"
                           "[triaxial]\nmaterial = \"pex\"\nwall_material = \"platen\"\n"
                           "strain_path = [0.0, 0.002]\nradius_max = 0.5\nconfining_stres = 1e6\n";
  try {
    parse_triaxial_scenario(text, "bad.toml");
    FAIL() << "expected io::InputError";
  } catch (const io::InputError& e) {
    const std::string all = e.what();
    EXPECT_NE(all.find("material \"pex\" is not defined"), std::string::npos) << all;
    EXPECT_NE(all.find("consolidated state"), std::string::npos) << all;
    EXPECT_NE(all.find("at least 4 grain diameters"), std::string::npos) << all;
    EXPECT_NE(all.find("did you mean 'confining_stress'"), std::string::npos) << all;
    EXPECT_NE(all.find("use linear_pfc"), std::string::npos) << all;
    EXPECT_GE(e.problems().size(), 5u);
  }
}

// The loading-fit window and the bond presets: values reach the scenario, a bad window and a
// negative bond strength name the key.
TEST(TriaxialSpec, LoadingWindowAndBonds) {
  const std::string base =
      std::string(kMaterials) + "[triaxial]\nmaterial = \"pe\"\nwall_material = \"platen\"\n";
  auto s = parse_triaxial_scenario(base + "loading_fit_window = [0.001, 0.002]\n", "t.toml");
  EXPECT_EQ(s.loading.loading_fit_from, 0.001);
  EXPECT_EQ(s.loading.loading_fit_to, 0.002);
  EXPECT_THROW(parse_triaxial_scenario(base + "loading_fit_window = [0.002, 0.001]\n", "t.toml"),
               io::InputError);
  const std::string preset = testing::preset_text("thesis_triaxial_bonded");
  s = parse_triaxial_scenario(preset, "thesis_triaxial_bonded.toml");
  EXPECT_EQ(s.system.run.contact_model, "linear_pfc+bond");
  const Material* pe = nullptr;
  for (const auto& m : s.system.materials)
    if (m.name == s.sample.material) pe = &m;
  ASSERT_NE(pe, nullptr);
  EXPECT_EQ(pe->bond_normal_strength, 5.0e4);
  EXPECT_EQ(pe->bond_shear_strength, 5.0e4);
  std::string bad = preset;
  bad.replace(bad.find("bond_shear_strength = 5.0e4"), 27, "bond_shear_strength = -1.0");
  try {
    parse_triaxial_scenario(bad, "bad.toml");
    FAIL() << "expected io::InputError";
  } catch (const io::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("bond_shear_strength"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace silosense::scenario
