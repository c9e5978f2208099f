// KEY=LO:HI option text; see param_range.hpp.
#include "io/param_range.hpp"

#include <cctype>
#include <cmath>
#include <cstdlib>

#include "fem/errors.hpp"
#include "io/toml_util.hpp"

namespace halewing::io {

std::string trimmed(std::string s) {
  while (!s.empty() && std::isspace((unsigned char)s.back())) s.pop_back();
  size_t i = 0;
  while (i < s.size() && std::isspace((unsigned char)s[i])) ++i;
  return s.substr(i);
}

bool parse_number(const std::string& s, double& v) {
  if (s.empty()) return false;
  char* end = nullptr;
  v = std::strtod(s.c_str(), &end);
  return end == s.c_str() + s.size() && std::isfinite(v);
}

std::pair<double, double> parse_range(const std::string& text, const std::string& what, const std::string& file,
                                      int line) {
  const auto colon = text.find(':');
  if (colon == std::string::npos) throw InputError(file, line, what + ": the range is LO:HI with two numbers");
  double v[2];
  const std::string part[2] = {trimmed(text.substr(0, colon)), trimmed(text.substr(colon + 1))};
  for (int i = 0; i < 2; ++i)
    if (!parse_number(part[i], v[i]))
      throw InputError(file, line, what + (i ? " HI" : " LO") + ": '" + part[i] + "' is not a number");
  if (!(v[0] < v[1])) throw InputError(file, line, what + ": LO must be below HI");
  return {v[0], v[1]};
}

ParamRange parse_param_range(const std::string& text, const toml::table& root, const std::string& file) {
  const auto eq = text.find('=');
  ParamRange p;
  if (eq != std::string::npos) p.key = trimmed(text.substr(0, eq));
  if (p.key.empty()) throw InputError(file, 0, "--param " + text + ": expected KEY=LO:HI");
  p.line = override_line(root, p.key);
  std::tie(p.lower, p.upper) = parse_range(trimmed(text.substr(eq + 1)), "--param " + p.key, file, p.line);
  return p;
}

}  // namespace halewing::io
