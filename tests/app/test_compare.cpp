// `halewing compare` on the uniform strip: FE mode shapes are uniform-beam modes, so the maximum
// difference of flap modes 1-4 must be below 1 % (the acceptance value); the outputs
// follow the contract; bad input leaves nothing behind.
#include <gtest/gtest.h>

#include "tests/app/file_text.hpp"

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

namespace fs = std::filesystem;
using nlohmann::json;

namespace {
const std::string kBin = HALEWING_BINARY_DIR "/bin/halewing";
const std::string kStrip = HALEWING_SOURCE_DIR "/examples/strip/strip.toml";
using halewing::test::slurp;
}  // namespace

TEST(Compare, UniformStripAgreesWithBeamTheory) {
  const fs::path out = fs::temp_directory_path() / ("halewing-test-compare-" + std::to_string(::getpid()));
  fs::remove_all(out);
  const int s = std::system((kBin + " compare " + kStrip + " --out " + out.string() + " > /dev/null 2>&1").c_str());
  ASSERT_EQ(WEXITSTATUS(s), 0);
  const json j = json::parse(slurp(out / "compare.json"));
  EXPECT_EQ(j["name"], "strip");
  EXPECT_EQ(j["stations"], 18);
  EXPECT_EQ(j["fit_order"], 10);
  std::map<std::string, json> by;
  for (const auto& m : j["modes"]) by[m["label"]] = m;
  for (const char* l : {"1B", "2B", "3B", "4B"}) {
    ASSERT_TRUE(by.count(l)) << l;
    EXPECT_LT(by[l]["max_difference_percent"].get<double>(), 1.0) << l;
    // Beam frequency with the spar's own stiffness: within the strip's FE-vs-theory error.
    EXPECT_NEAR(by[l]["beam_frequency_hz"].get<double>() / by[l]["frequency_hz"].get<double>(), 1.0, 0.015) << l;
    EXPECT_TRUE(fs::exists(out / by[l]["figure"].get<std::string>()));
  }
  ASSERT_TRUE(by.count("1C") && by.count("1T"));
  const std::string html = slurp(out / "report.html");
  EXPECT_NE(html.find("data:image/png;base64,"), std::string::npos);  // self-contained
  EXPECT_NE(html.find("Inputs and assumptions"), std::string::npos);
  EXPECT_NE(html.find("strip.msh"), std::string::npos);                // the input file is shown
  EXPECT_TRUE(fs::exists(out / "report.md"));
  fs::remove_all(out);
}

TEST(Compare, MissingModelIsAnInputError) {
  const fs::path out = fs::temp_directory_path() / ("halewing-test-compare-bad-" + std::to_string(::getpid()));
  fs::remove_all(out);
  const int s = std::system(
      (kBin + " compare /nonexistent/model.toml --out " + out.string() + " > /dev/null 2>&1").c_str());
  EXPECT_EQ(WEXITSTATUS(s), 2);
  EXPECT_FALSE(fs::exists(out));
}
