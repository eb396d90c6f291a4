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
  /// Wall-clock time of the samples and the processes (MPI ranks) that ran
  /// them: not in FullReport() nor ToJson(), whose bytes depend only on the
  /// input and the options (not on threads, ranks or time); TimingLine() says them.
  double elapsed_s = 0, sims_per_second = 0;
  int ranks = 1;

  std::string FullReport() const;
  nlohmann::json ToJson() const;
  /// "N samples in X s (Y simulations/s), T threads[ x K processes]", for stderr.
  std::string TimingLine() const;
};

/// The start of sample `sample_seed` (deterministic). @throws InputError when
/// no admissible start is found in 1000 draws.
VecX DrawStart(const Formation& f, double radius_fraction, std::uint64_t sample_seed);

/// The seed of sample `index` of a campaign with `seed`.
std::uint64_t SampleSeed(std::uint64_t seed, int index);

/// The object of one sample alone (`campaign --sample-seed`): the
/// simulation's ToJson() plus name, sample_seed and initial (the start, one
/// row per agent).
nlohmann::json SampleJson(const Formation& f, const SimulationResult& r, const VecX& start, std::uint64_t sample_seed);

/// Runs the campaign. @throws InputError for missing gains/gamma or bad options.
/// The same as FinishCampaign(f, spectrum, o, RunSamples(f, spectrum, o, all indices)).
CampaignResult RunCampaign(const Formation& f, const SpectrumResult& spectrum, const CampaignOptions& options);

// A campaign split across processes (apps/mpi_campaign.cc; MPI stays out of
// the libraries): every process validates with ValidateCampaign, runs its
// share SampleShare(...) with RunSamples, the outcomes travel as
// SerializeOutcomes bytes, and one process calls FinishCampaign on all of
// them. Each sample's start comes from SampleSeed(seed, index) alone, and
// FinishCampaign sorts by index before reducing, so the result is the same
// bytes whatever the split.

/// What RunCampaign checks before any sample: the options, the gains, γ and
/// that (7) admits a start. @throws InputError.
void ValidateCampaign(const Formation& f, const CampaignOptions& options);

/// The sample indices of process `rank` of `ranks`: rank, rank + ranks, ...
std::vector<int> SampleShare(int samples, int rank, int ranks);

/// Simulates the samples `indices` on options.threads threads (progress
/// counts them: done of indices.size()); the outcomes in the order of `indices`.
std::vector<SampleOutcome> RunSamples(const Formation& f, const SpectrumResult& spectrum,
                                      const CampaignOptions& options, const std::vector<int>& indices);

/// Statistics, worst cases and the falsifier from the outcomes of samples
/// 0 .. options.samples - 1 given in any order (merged by index first).
/// threads, ranks and elapsed_s are left for the caller.
/// @throws std::logic_error when an index is missing, repeated or out of range.
CampaignResult FinishCampaign(const Formation& f, const SpectrumResult& spectrum, const CampaignOptions& options,
                              std::vector<SampleOutcome> outcomes);

/// Outcomes as bytes (doubles bit for bit) and back, to send them between
/// processes. ParseOutcomes @throws std::runtime_error on malformed bytes.
std::string SerializeOutcomes(const std::vector<SampleOutcome>& outcomes);
std::vector<SampleOutcome> ParseOutcomes(const std::string& bytes);

/// Simulates one sample alone (reproduces a worst case), with full options.
SimulationResult RunSample(const Formation& f, const SpectrumResult& spectrum, double radius_fraction,
                           std::uint64_t sample_seed, const SimulateOptions& options);

}  // namespace bearing_cert::analysis
