#pragma once
// A file's whole content (empty when it cannot be read): the app tests compare outputs as text.
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace halewing::test {

inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace halewing::test
