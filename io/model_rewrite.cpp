// MODEL.toml with new values; see model_rewrite.hpp.
#include "io/model_rewrite.hpp"

#include <sstream>

#include "io/toml_util.hpp"

namespace halewing::io {

std::string rewritten_model_toml(toml::table root, const std::string& model_file,
                                 const std::vector<std::pair<std::string, double>>& values,
                                 const std::filesystem::path& out_dir, const std::string& header) {
  namespace fs = std::filesystem;
  for (const auto& [k, v] : values) apply_override(root, model_file, k, v);
  if (toml::table* mesh = root["mesh"].as_table())
    if (auto f = (*mesh)["file"].value<std::string>(); f && fs::path(*f).is_relative()) {
      const fs::path target = fs::absolute(fs::path(model_file).parent_path() / *f).lexically_normal();
      const fs::path rel = target.lexically_relative(fs::absolute(out_dir).lexically_normal());
      mesh->insert_or_assign("file", rel.empty() ? target.string() : rel.string());
    }
  std::ostringstream os;
  os << header << root << "\n";
  return os.str();
}

}  // namespace halewing::io
