// The commands a newcomer copies from the README and the docs must work as printed: every
// examples/... input they name exists, and every `build/bin/halewing CMD` is a command the binary
// has. (The README named examples/wing/wing.toml and examples/flutter/tang-dowell.toml, which did
// not exist.) The examples themselves are run by their own tests and by scripts/demo.
#include <gtest/gtest.h>

#include "tests/app/file_text.hpp"
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {

const fs::path kSource = HALEWING_SOURCE_DIR;
const std::string kBinary = std::string(HALEWING_BINARY_DIR) + "/bin/halewing";

using halewing::test::slurp;

// README.md, docs/*.md and the examples' own "Sample run" comments.
std::vector<fs::path> documents() {
  std::vector<fs::path> docs = {kSource / "README.md"};
  for (const auto& e : fs::directory_iterator(kSource / "docs"))
    if (e.path().extension() == ".md") docs.push_back(e.path());
  for (const auto& e : fs::recursive_directory_iterator(kSource / "examples"))
    if (e.path().extension() == ".toml") docs.push_back(e.path());
  return docs;
}

TEST(DocsExamples, EveryNamedExampleInputExists) {
  const std::regex path_re(R"(examples/[A-Za-z0-9_./-]+\.(toml|msh|geo|sh))");
  int named = 0;
  for (const fs::path& doc : documents()) {
    const std::string text = slurp(doc);
    for (std::sregex_iterator it(text.begin(), text.end(), path_re), end; it != end; ++it) {
      ++named;
      EXPECT_TRUE(fs::exists(kSource / it->str())) << doc.filename() << " names " << it->str() << ", which does not exist";
    }
  }
  EXPECT_GT(named, 10);  // the README alone names more than ten
}

TEST(DocsExamples, EveryReadmeCommandExists) {
  const std::regex cmd_re(R"(build/bin/halewing ([a-z][a-z-]*))");
  const std::string text = slurp(kSource / "README.md");
  std::set<std::string> commands;
  for (std::sregex_iterator it(text.begin(), text.end(), cmd_re), end; it != end; ++it) commands.insert((*it)[1]);
  EXPECT_GE(commands.size(), 8u);  // modes, mesh, sweep, compare, flutter, lco, export, convert
  // `halewing NOSUCH --help` prints the top-level help and exits 0 (CLI11), so the exit status
  // alone proves nothing: a command's own help has the usage line "Usage: .../halewing CMD ...".
  const fs::path help = fs::temp_directory_path() / ("halewing-readme-help-" + std::to_string(::getpid()));
  for (const std::string& c : commands) {
    const int w = std::system((kBinary + " " + c + " --help > " + help.string() + " 2>&1").c_str());
    EXPECT_TRUE(WIFEXITED(w) && WEXITSTATUS(w) == 0) << "README: `halewing " << c << " --help` failed";
    const std::regex usage("Usage: \\S*halewing " + c + " ");
    EXPECT_TRUE(std::regex_search(slurp(help), usage)) << "README: `halewing " << c << "` is not a command";
  }
  fs::remove(help);
}

}  // namespace
