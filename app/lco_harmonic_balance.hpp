#pragma once
// `halewing lco` with [lco] method = "harmonic-balance" (docs/lco.md): the Hopf point of the
// nonlinear wing's equilibrium, the limit-cycle branch by harmonic balance and pseudo-arclength
// continuation, folds, Floquet/Hill stability; bifurcation.csv, lco.json, bifurcation plots.
#include <string>

#include "io/aero_input.hpp"

namespace halewing::app {

int run_lco_harmonic_balance(const io::AeroInput& in, const std::string& input, const std::string& out_opt, bool quiet);

}  // namespace halewing::app
