// The one pipeline every subcommand and the report call: spectrum → check or
// design → certificate → simulation, each stage run at most once, on one
// resolved Problem. Renderers (reports/, apps/) only format an Assessment.
#pragma once

#include <functional>
#include <optional>
#include <string>

#include "analysis/simulate.h"
#include "lib/design.h"
#include "lib/problem.h"
#include "lib/spectrum.h"
#include "verify/certify.h"

namespace bearing_cert {

/// Which stages to run, and their options.
struct AssessOptions {
  SpectrumOptions spectrum;
  CertifyOptions certify;  ///< certify.normalize also selects p0' for design and simulation
  analysis::SimulateOptions simulate;
  bool check = false;        ///< exact rigidity and enclosures alone (`check`)
  bool design = false;       ///< floating-point conditions and thresholds (`design`)
  bool certificate = false;  ///< the full certificate (`certify`, `report`); implies check's enclosures
  bool simulation = false;   ///< simulate the law (`simulate`, `report`); needs design
  /// Called with a short description before each long stage (may be empty).
  std::function<void(const std::string&)> progress;
};

/// What the stages computed; a stage not asked for is empty.
struct Assessment {
  SpectrumResult spectrum;
  std::optional<CheckCertificate> check;
  std::optional<DesignResult> design;
  std::optional<CertifyResult> certificate;
  std::optional<analysis::SimulationResult> simulation;
  /// p(t0) the design and the simulation used: p0, or p0' with --normalize.
  VecX start;
  bool start_normalized = false;
};

/// Runs the stages asked for. Input errors (a missing gain, --normalize of a
/// start at one point, a bad option) are raised before any long computation.
/// @throws InputError; numerical outcomes are in the Assessment.
Assessment Assess(const Problem& problem, const AssessOptions& options);

}  // namespace bearing_cert
