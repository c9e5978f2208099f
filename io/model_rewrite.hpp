#pragma once
// A MODEL.toml with new values of some of its numeric keys: the file that `halewing update` writes
// as updated.toml and `halewing design` as designed.toml.
#include <toml++/toml.h>

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace halewing::io {

// The tree `root` of `model_file` with every (dotted key, value) set by io::apply_override, and a
// relative [mesh] file rewritten relative to `out_dir` (where the result is written) so that the new
// file still finds its mesh. Returned as TOML text after `header` (comment lines, each ending in a
// newline; may be empty). Comments of the original are not kept (toml++ drops them).
std::string rewritten_model_toml(toml::table root, const std::string& model_file,
                                 const std::vector<std::pair<std::string, double>>& values,
                                 const std::filesystem::path& out_dir, const std::string& header);

}  // namespace halewing::io
