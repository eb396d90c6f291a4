// Baselines from the paper's references, and the comparison of all three laws
// from the same start and from starts at growing distance.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "analysis/simulate.h"
#include "lib/formation.h"
#include "lib/spectrum.h"

namespace bearing_cert::analysis {

/// The three laws compared.
///  - kPrescribedTime: the paper's (2)/(18) with μ of (3) or (23).
///  - kExponential: Zhao–Zelazo [13], u_i = −k Σ_{j∈N_i} P_{g_ij} g*_ij, constant k.
///  - kFiniteTime: in the spirit of [17], u_i = −k Σ_{j∈N_i} sig_α(P_{g_ij} g*_ij)
///    with the vector power sig_α(x) = ‖x‖^{α−1} x (0 for x = 0), 0 < α < 1.
///    Each edge term stays antisymmetric and orthogonal to e_ij, so, like the
///    other two laws, it keeps the centroid and the scale (leaderless).
/// Leaders never move under any of them.
enum class Law { kPrescribedTime, kExponential, kFiniteTime };
const char* ToString(Law law);

/// Options of a baseline run (integrated in t).
struct BaselineOptions {
  /// Constant gain k of both baselines; unset = BaselineGain: a + b h/T
  /// (a + b h/T̄ under (23)), the prescribed-time law's gain at t0, so all
  /// three start with the same gain.
  std::optional<double> gain;
  /// Exponent α of the finite-time law.
  double alpha = 0.5;
  double rtol = 1e-9;
  /// The finite-time law's right-hand side is only Hölder where an edge term
  /// vanishes, so steps cost ~rtol^{-1/2}: it gets its own, looser tolerance
  /// (its settling time agrees to 5 digits with rtol = 1e-9).
  double rtol_finite_time = 1e-6;
  /// The run ends when ‖δ‖ ≤ end_level (absolute) or at t − t0 = t_max_factor·T.
  double end_level = 1e-14;
  double t_max_factor = 50;
  /// Tail where the input exponents are fitted: ‖δ‖ ≤ tail_start·‖δ(t0)‖.
  double tail_start = 1e-4;
  /// Absolute levels ε whose first crossing time is reported.
  std::vector<double> crossing_levels;
  long max_steps = 2000000;
  void Validate() const;
};

/// What one law did from one start.
struct LawRun {
  Law law = Law::kExponential;
  std::string form;  ///< the exact law integrated
  double gain = 0;
  double delta0 = 0, delta_end = 0, t_end = 0;
  std::vector<std::optional<double>> crossing_times;  ///< t − t0 per level
  /// Time at which δ is exactly 0: T for the prescribed-time law (δ underflows
  /// as s → ∞), none for the exponential law, the settling time for the
  /// finite-time law (estimated by the end_level crossing).
  std::optional<double> convergence_time;
  std::string convergence_note;
  double peak_input = 0;
  double min_distance = 0;
  /// Input exponents on the tail: ν = d ln X / d ln‖δ‖ for X = ‖u‖, ‖du/dt‖.
  /// X → 0 with δ iff ν > 0; C¹ (du/dt continuous at convergence) iff ν_du > 0.
  std::optional<double> nu_u, nu_du;
  std::optional<bool> bounded, c1;
  std::string smoothness_evidence;
  long steps = 0;
  std::string status = "ok";
};

/// Integrates one baseline law from the formation's initial condition.
/// @throws InputError for missing gains or an invalid option.
LawRun SimulateBaseline(const Formation& f, Law law, const BaselineOptions& options = {});

/// The prescribed-time law's run expressed as a LawRun.
LawRun FromSimulation(const SimulationResult& r, const std::vector<double>& levels);

/// Options of `compare`.
struct CompareOptions {
  /// Starts: the file's start, and the same direction scaled so that
  /// ‖δ(t0)‖ = q·(d*_min − γ)/√n for each q (kept only when admissible: (7)
  /// holds, and for leaderless starts after normalisation to p̄*, s*).
  std::vector<double> fractions = {0.001, 0.01, 0.1, 0.5, 0.95};
  /// Absolute tolerances, as multiples of ‖r*‖ = √n s*.
  double coarse = 1e-3, fine = 1e-9;
  SimulateOptions simulate;
  BaselineOptions baseline;
};

struct CompareStart {
  std::string label;  ///< "file" or "q = ..."
  double delta0 = 0;
  std::vector<LawRun> runs;  ///< prescribed-time, exponential, finite-time
};

struct CompareResult {
  double r_star = 0, coarse_level = 0, fine_level = 0, T = 0;
  std::vector<CompareStart> starts;
  std::vector<std::string> skipped;  ///< starts dropped as inadmissible
  std::vector<Judgement> judgements;
  std::string FullReport() const;
  nlohmann::json ToJson() const;
};

/// Runs the three laws from every start. @throws InputError (missing data).
CompareResult Compare(const Formation& f, const SpectrumResult& spectrum, const CompareOptions& options = {});

/// The constant gain of both baselines when BaselineOptions::gain is unset,
/// and the gain reported for the prescribed-time law: its gain at t0,
/// a + b μ̇/μ(t0) = a + b h/T for (3), a + b h/T̄ for (23) (Schedule::initial_gain).
double BaselineGain(const Gains& g);

}  // namespace bearing_cert::analysis
