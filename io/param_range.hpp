#pragma once
// Command-line text of the form KEY=LO:HI and its pieces, one reading for every command that takes
// parameter bounds (`halewing update --param`, `halewing design --param` / `--avoid`) and the
// KEY=VALUE options around them (`--set`, `--start`, `--prior`, `--weight`).
// Bad text throws InputError(file, line, "WHAT: ...").
#include <toml++/toml.h>

#include <string>
#include <utility>

namespace halewing::io {

// s without leading and trailing white space.
std::string trimmed(std::string s);

// The whole of s as a finite number (strtod); false for empty text, trailing characters, inf, nan.
bool parse_number(const std::string& s, double& v);

// "LO:HI": two finite numbers, LO < HI. Errors name `what`: "WHAT: the range is LO:HI with two
// numbers", "WHAT LO: 'x' is not a number" (or HI), "WHAT: LO must be below HI".
std::pair<double, double> parse_range(const std::string& text, const std::string& what, const std::string& file,
                                      int line);

// "KEY=LO:HI" (`--param`): the key (trimmed), its line in the model file (io::override_line: the
// key's line, or of the deepest table it reaches) and the bounds by parse_range with WHAT =
// "--param KEY" at that line. No '=' or an empty key: "--param TEXT: expected KEY=LO:HI" (line 0).
// Whether KEY is a numeric key of the model is the caller's check (io::apply_override).
struct ParamRange {
  std::string key;
  double lower = 0, upper = 0;
  int line = 0;
};
ParamRange parse_param_range(const std::string& text, const toml::table& root, const std::string& file);

}  // namespace halewing::io
