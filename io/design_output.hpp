#pragma once
// Outputs of `halewing design` (docs/design.md): design.json, designed.toml and report.html.
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <toml++/toml.h>

#include "calibration/design.hpp"
#include "modal/sweep.hpp"

namespace halewing::io {

struct DesignReport {
  std::string model_file;
  calibration::DesignProblem problem;
  double tolerance_percent = 1;
  bool evaluate_only = false;  // --evaluate-only: the start point's frequencies and elasticities, no search
  calibration::DesignResult result;
};

// design.json: the contract's `parameters` [{key, value}], `targets` [{name, target, achieved}] and
// `reached`; plus per parameter lower, upper, start, at_bound, method; per target label, mode,
// error_percent; constraints [{description, value, limit, satisfied}], total_mass, message,
// elasticity {rows (target names), columns (keys), values, range_scaled}, starts, history, solves,
// seconds, warnings.
nlohmann::json design_json(const DesignReport& r);

// The HTML report (io/report.hpp): summary, targets, parameters, constraints, the elasticity table
// (every target x every parameter), the starts and the evaluation history.
std::string design_html(const DesignReport& r);

// designed.toml: io::rewritten_model_toml (io/model_rewrite.hpp).

// Design maps of a two-key sweep (`halewing sweep --set A=... --set B=...`): one contour figure per
// core label (1B, 2B, 1C, 1T) of its frequency over (A, B), `contour_f<label>.png` and `.svg` in `dir`.
// A label lost or failed at any grid point gets no figure; the names of the figures written are
// returned, the skipped labels with the reason in `skipped`. Nothing is written for other key counts.
std::vector<std::string> write_sweep_contours(const std::filesystem::path& dir, const modal::SweepResult& r,
                                              const std::string& title, std::vector<std::string>* skipped = nullptr);

}  // namespace halewing::io
