// Dotted model keys (sweep --set, update --param, design --param) reaching entries of arrays of
// tables: material.NAME.KEY, section.GROUP.KEY, point_mass.N.KEY (io::apply_override).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "fem/errors.hpp"
#include "io/toml_util.hpp"

#include "tests/app/run_halewing.hpp"

namespace fs = std::filesystem;

namespace {
const char* kModel = R"(name = "m"
[[material]]
name = "steel"
E = 200e9
rho = 7850.0

[[material]]
name = "alu"
E = 70e9

[[section]]
group = "plate"
thickness = 0.001

[[point_mass]]
mass = 0.1

[[point_mass]]
mass = 0.2
)";
}  // namespace

TEST(DottedKeys, ReachArrayEntriesByNameGroupAndPosition) {
  toml::table root = toml::parse(kModel);
  halewing::io::apply_override(root, "m.toml", "material.alu.E", 71e9);
  halewing::io::apply_override(root, "m.toml", "section.plate.thickness", 0.002);
  halewing::io::apply_override(root, "m.toml", "point_mass.2.mass", 0.25);
  EXPECT_EQ(root["material"][0]["E"].value<double>(), 200e9);  // the other entry untouched
  EXPECT_EQ(root["material"][1]["E"].value<double>(), 71e9);
  EXPECT_EQ(root["section"][0]["thickness"].value<double>(), 0.002);
  EXPECT_EQ(root["point_mass"][0]["mass"].value<double>(), 0.1);
  EXPECT_EQ(root["point_mass"][1]["mass"].value<double>(), 0.25);
  // The line reported for a key is the line of its entry's key (alu's E is on line 9, the second mass on 19).
  EXPECT_EQ(halewing::io::override_line(toml::parse(kModel), "material.alu.E"), 9);
  EXPECT_EQ(halewing::io::override_line(toml::parse(kModel), "point_mass.2.mass"), 19);
}

TEST(DottedKeys, UnknownEntryIsAnInputErrorWithItsLine) {
  toml::table root = toml::parse(kModel);
  for (const char* bad : {"material.copper.E", "point_mass.3.mass", "point_mass.0.mass", "material.steel.name"}) {
    try {
      halewing::io::apply_override(root, "m.toml", bad, 1.0);
      ADD_FAILURE() << bad << " was accepted";
    } catch (const halewing::InputError& e) {
      EXPECT_EQ(e.where().file, "m.toml") << bad;
      EXPECT_GT(e.where().line, 0) << bad << ": " << e.what();
    }
  }
}

// End to end through `halewing sweep`: with nu fixed, K scales with E and M does not, so every
// frequency of the strip scales exactly as sqrt(E): 100 GPa against 200 GPa gives 1/sqrt(2).
TEST(DottedKeys, SweepOverAMaterialByNameScalesFrequenciesAsSqrtE) {
  const fs::path out = halewing::test::scratch_path("dotted");
  ASSERT_EQ(halewing::test::halewing_status(std::string("sweep ") + HALEWING_SOURCE_DIR +
                                            "/examples/strip/strip.toml --set material.steel.E=100e9,200e9 --out " +
                                            out.string()),
            0);
  std::ifstream in(out / "sweep.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  ASSERT_EQ(j["points"].size(), 2u);
  const auto& m0 = j["points"][0]["modes"];
  const auto& m1 = j["points"][1]["modes"];
  ASSERT_EQ(m0.size(), m1.size());
  ASSERT_GE(m0.size(), 4u);
  for (size_t k = 0; k < m0.size(); ++k) {
    const double ratio = m0[k]["frequency_hz"].get<double>() / m1[k]["frequency_hz"].get<double>();
    // Eigenvalue residual tolerance of the solver (~1e-8 relative) bounds the difference.
    EXPECT_NEAR(ratio, 1.0 / std::sqrt(2.0), 1e-6) << m0[k]["label"];
  }
  fs::remove_all(out);
}
