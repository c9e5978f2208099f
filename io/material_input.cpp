#include "io/material_input.hpp"

#include "fem/errors.hpp"
#include "io/format.hpp"
#include "io/toml_util.hpp"

namespace halewing::io {
namespace {

SourceRef at_key(const toml::table& t, const std::string& file, const std::string& key) {
  const toml::node* n = key.empty() ? nullptr : t.get(key);
  return n ? where(file, *n) : where(file, t);
}

}  // namespace

void check_modulus_units(const std::string& material, const char* key, double value, const toml::table& t,
                         const std::string& file) {
  if (value > 1e13)
    throw InputError(at_key(t, file, key), "material '" + material + "': " + key + " = " + format_g(value) +
                                               " Pa is beyond any material (at most 1e13 Pa); moduli are in Pa");
}

void check_material(const fem::Material& m, const toml::table& t, const std::string& file) {
  if (const fem::MaterialProblem p = fem::material_problem(m))
    throw InputError(at_key(t, file, p.key), "material '" + m.name + "': " + p.message);
  if (!m.orthotropic()) check_modulus_units(m.name, "E", m.E, t, file);
  if (m.rho > 1e5)
    throw InputError(at_key(t, file, "rho"), "material '" + m.name + "': rho = " + format_g(m.rho) +
                                                 " kg/m^3 is beyond any material (at most 1e5); rho is in kg/m^3");
}

}  // namespace halewing::io
