#pragma once
// The checks of a material read from a TOML table, for every reader of [[material]] (a mesh model's
// materials, a wing model's overrides of steel, aluminium and balsa): fem::material_problem's rule
// set (the one that assembly and the elements apply), then the plausibility bounds of input in SI
// units (a modulus above 1e13 Pa or a density above 1e5 kg/m^3 is almost always a unit slip).
// The error points at the offending key's line, or at the table where the key is not written.
#include <string>

#include <toml++/toml.h>

#include "fem/material.hpp"

namespace halewing::io {

void check_material(const fem::Material& m, const toml::table& t, const std::string& file);

// The plausibility bound alone, for a constant checked before the material is complete
// (the orthotropic constants, one by one).
void check_modulus_units(const std::string& material, const char* key, double value, const toml::table& t,
                         const std::string& file);

}  // namespace halewing::io
