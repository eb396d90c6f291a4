// Monte Carlo campaigns over admissible initial conditions, and an NLopt
// falsifier that hunts for a start whose measured peak input exceeds the bound.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "analysis/simulate.h"
#include "lib/formation.h"
#include "lib/spectrum.h"

namespace bearing_cert::analysis {

/// Options of a campaign.
struct CampaignOptions {
  int samples = 100;
  std::uint64_t seed = 1;
  /// Worker threads; 0 = std::thread::hardware_concurrency().
  int threads = 0;
  /// Starts: direction uniform on the sphere of the moving coordinates, radius
  /// uniform in (0, radius_fraction·(d*_min − γ)/√n); leaderless starts are
  /// then normalised (p̄ = p̄*, s = s*) and redrawn unless (7) still holds.
  double radius_fraction = 0.999;
  /// Simulation options of every sample. The defaults of a campaign stop the
  /// s-phase at the stated end ‖δ‖ ≤ 1e-100‖δ(t0)‖ (see SimulateOptions).
  SimulateOptions simulate = DefaultSimulate();
  /// How many worst cases to list per figure.
  int worst = 3;
  /// The falsifier: COBYLA over admissible starts that meet the theorem's
  /// hypotheses, maximising measured peak / the bound (12)–(14) as design
  /// evaluates it in floating point (an estimate, not a certificate).
  bool falsify = true;
  int falsify_maxeval = 200;
  /// Called after each sample (from worker threads, serialised).
  std::function<void(int done, int total)> progress;

  static SimulateOptions DefaultSimulate() {
    SimulateOptions o;
    o.rtol = 1e-9;
    o.record = false;
    o.post_time = 0;
    o.stop_ratio = 1e-100;
    return o;
  }
  /// @throws InputError naming a bad option.
  void Validate() const;
};

/// One sample's outcome.
struct SampleOutcome {
  int index = 0;
  std::uint64_t seed = 0;
  double delta0 = 0;
  bool hypotheses_hold = false;
  std::vector<std::optional<bool>> holds;  ///< per claim (CampaignResult::claims)
  double delta_final = 0, min_distance = 0;
  std::optional<double> peak_ratio;      ///< measured peak / design's floating-point bound (12)–(14)
  std::optional<double> tail_rel_error;  ///< |κ − bλ|/bλ
  double envelope_ratio = 0;
  double elapsed_ms = 0;
  std::string status;
};

struct ClaimStats {
  std::string name;
  int yes = 0, no = 0, undecided = 0;
  int yes_h = 0, no_h = 0, undecided_h = 0;  ///< among samples meeting the hypotheses
};

/// A worst case for one figure: which sample, its seed, its value.
struct WorstCase {
  std::string figure;
  int index = 0;
  std::uint64_t seed = 0;
  double value = 0;
};

struct FalsifierResult {
  bool ran = false;
  std::string message;
  int evaluations = 0;
  double best_ratio = 0;  ///< largest measured peak / bound found
  VecX best_start;        ///< positions
  bool exceeded = false;  ///< a start beat the bound: a bug somewhere
};

struct CampaignResult {
  std::string status = "ok";
  std::string message;
  int samples = 0, threads = 0;
  std::uint64_t seed = 0;
  std::vector<std::string> claims;
  std::vector<ClaimStats> stats;
  std::vector<SampleOutcome> outcomes;
  std::vector<WorstCase> worst;
  int hypotheses_count = 0;
  std::optional<double> max_peak_ratio, mean_peak_ratio;
  double b = 0, b_sharp_bounded = 0, b_sharp_c1 = 0;
  FalsifierResult falsifier;
  double elapsed_s = 0, sims_per_second = 0;

  std::string FullReport() const;
  nlohmann::json ToJson() const;
};

/// The start of sample `sample_seed` (deterministic). @throws InputError when
/// no admissible start is found in 1000 draws.
VecX DrawStart(const Formation& f, double radius_fraction, std::uint64_t sample_seed);

/// The seed of sample `index` of a campaign with `seed`.
std::uint64_t SampleSeed(std::uint64_t seed, int index);

/// Runs the campaign. @throws InputError for missing gains/gamma or bad options.
CampaignResult RunCampaign(const Formation& f, const SpectrumResult& spectrum, const CampaignOptions& options);

/// Simulates one sample alone (reproduces a worst case), with full options.
SimulationResult RunSample(const Formation& f, const SpectrumResult& spectrum, double radius_fraction,
                           std::uint64_t sample_seed, const SimulateOptions& options);

}  // namespace bearing_cert::analysis
