// Analysis subcommands (simulate, compare, campaign): parse, call one
// analysis/ entry point, print its Result.
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "analysis/baselines.h"
#include "analysis/campaign.h"
#include "analysis/json_contract.h"
#include "analysis/simulate.h"
#include "apps/commands.h"
#include "apps/mpi_campaign.h"
#include "lib/errors.h"
#include "reports/export.h"

namespace bearing_cert::apps {

namespace an = bearing_cert::analysis;

namespace {

struct SimulateArgs {
  Common c;
  std::string out;
  std::string export_dir;
  bool has_out = false, has_export = false;
  bool force = false;
  std::string method = "fehlberg78";
  std::string coordinates = "polar";
  double rtol = an::SimulateOptions{}.rtol;
  double tolerance = an::SimulateOptions{}.tolerance;
  double post_time = -1;
  double s_max = an::SimulateOptions{}.s_max;
  int grid = an::SimulateOptions{}.grid;
  bool no_project = false;
};

void AddSimulateOptions(CLI::App* cmd, SimulateArgs& a, bool with_out) {
  if (with_out) {
    // Given at all (even as an empty string, which OutputDirectory refuses).
    cmd->add_option_function<std::string>(
           "--out",
           [&a](const std::string& v) {
             a.out = v;
             a.has_out = true;
           },
           "Write trajectory.csv to the new directory DIR (made beside it, then renamed into place)")
        ->type_name("DIR");
    cmd->add_option_function<std::string>(
           "--export",
           [&a](const std::string& v) {
             a.export_dir = v;
             a.has_export = true;
           },
           "Write the trajectory and the inputs u to the new directory DIR: trajectory.csv, inputs.csv and "
           "one MATLAB file trajectory.mat")
        ->type_name("DIR");
    cmd->add_flag("--force", a.force,
                  "Replace an existing --out/--export DIR, only one bearing-cert wrote (stamped .bearing-cert-output)");
  }
  cmd->add_option("--method", a.method, "Embedded Runge-Kutta pair: fehlberg78 (default) or dopri5")
      ->check(CLI::IsMember({"fehlberg78", "dopri5"}));
  cmd->add_option("--coordinates", a.coordinates,
                  "s-phase state: polar (delta = e^z y, default) or deviation (delta itself, docs/theory.md 5.2)")
      ->check(CLI::IsMember({"polar", "deviation"}));
  cmd->add_option("--rtol", a.rtol, "Norm-wise relative error per step (default 1e-10)");
  cmd->add_option("--tolerance", a.tolerance, "time_to_tolerance: first t with ||delta|| <= tolerance ||delta(t0)||");
  cmd->add_option("--post-time", a.post_time, "Time simulated after t0+T (default T/4 for (3), T for (23))");
  cmd->add_option("--s-max", a.s_max, "Stated end of the s = ln(mu) integration (0 = none; default 1e5)");
  cmd->add_option("--grid", a.grid, "Output rows uniform in t on [t0, t0+T) (then one per decade of ||delta||)");
  cmd->add_flag("--no-project", a.no_project,
                "Leaderless: do not project onto the centroid/scale invariants (shows why it is needed)");
}

an::SimulateOptions SimOptions(const SimulateArgs& a) {
  an::SimulateOptions o;
  o.method = a.method == "dopri5" ? an::SimulateOptions::Method::kDopri5 : an::SimulateOptions::Method::kFehlberg78;
  o.coordinates = a.coordinates == "deviation" ? an::SimulateOptions::Coordinates::kDeviation
                                               : an::SimulateOptions::Coordinates::kPolar;
  o.rtol = a.rtol;
  o.tolerance = a.tolerance;
  o.post_time = a.post_time;
  o.s_max = a.s_max;
  o.grid = a.grid;
  o.project = !a.no_project;
  o.record = a.has_out || a.has_export;
  o.Validate();
  return o;
}

int RunSimulate(const SimulateArgs& a) {
  AssessOptions ao = AssessOpts(a.c);
  ao.simulate = SimOptions(a);
  ao.design = true;  // the envelope (11) and the peak bound are judged against design's estimates
  ao.simulation = true;
  const Problem p = LoadProblem(a.c, Needs::kControl);
  const Formation& f = p.formation();
  // The output directories are checked (and staged) before the simulation runs.
  RequireSeparateOutputs("--out", a.out, "--export", a.export_dir);
  const std::vector<std::string> inputs = {a.c.file};
  std::optional<OutputDirectory> out, ex;
  if (a.has_out) out.emplace("--out", a.out, a.force, inputs, "simulate");
  if (a.has_export) ex.emplace("--export", a.export_dir, a.force, inputs, "simulate");
  ProgressLine progress(a.c.command, ProgressLine::Wanted(a.c.quiet));
  ao.progress = progress.PhaseCallback();
  const Assessment as = Assess(p, ao);
  progress.Done();
  const an::SimulationResult& r = *as.simulation;
  nlohmann::json j = r.ToJson();
  j["name"] = f.name;
  std::string text = "Formation: " + f.name + "\n" + r.FullReport();
  if (out) {
    an::WriteTrajectoryCsv(r, f.d, out->staging(), a.c.file);
    out->Commit();
    const std::string path = out->dir() + "/trajectory.csv";
    j["trajectory_csv"] = path;
    text += "  Trajectory: " + path + " (" + std::to_string(r.rows.size()) + " rows)\n";
  }
  if (ex) {
    const std::vector<std::string> files = WriteSimulationExport(f, r, ex->staging(), a.c.file);
    ex->Commit();
    std::string names;
    for (const std::string& n : files) names += (names.empty() ? "" : ", ") + n;
    text += "  Exported to " + ex->dir() + ": " + names + " (" + std::to_string(r.rows.size()) + " rows)\n";
  }
  Print(a.c, j, text);
  return r.status == an::SimulationStatus::kFailed ? 1 : 0;
}

struct CompareArgs {
  SimulateArgs sim;
  double alpha = 0.5;
  double gain = 0;
  std::vector<double> fractions = an::CompareOptions{}.fractions;
};

int RunCompare(const CompareArgs& a) {
  an::CompareOptions o;
  o.simulate = SimOptions(a.sim);
  o.simulate.record = false;
  o.baseline.alpha = a.alpha;
  if (a.gain > 0) o.baseline.gain = a.gain;
  o.fractions = a.fractions;
  const Problem p = LoadProblem(a.sim.c, Needs::kControl);
  const Formation& f = p.formation();
  const an::CompareResult r = an::Compare(f, Assess(p, AssessOpts(a.sim.c)).spectrum, o);
  nlohmann::json j = r.ToJson();
  j["name"] = f.name;
  j["gains"] = contract::GainsJson(p.gains);
  j["gamma"] = p.gamma;
  Print(a.sim.c, j, "Formation: " + f.name + "\n" + r.FullReport());
  return 0;
}

struct CampaignArgs {
  Common c;
  int samples = 100;
  std::uint64_t seed = 1;
  int threads = 0;
  double radius = an::CampaignOptions{}.radius_fraction;
  std::uint64_t sample_seed = 0;
  bool has_sample_seed = false;
  bool no_falsify = false;
  int falsify_evals = an::CampaignOptions{}.falsify_maxeval;
  double rtol = an::CampaignOptions::DefaultSimulate().rtol;
  bool timing = false;
};

int RunSampleAlone(const CampaignArgs& a, const Problem& problem, const SpectrumResult& s,
                   const an::CampaignOptions& o) {
  // One sample alone, full report (the same options as inside the campaign).
  const Formation& f = problem.formation();
  Formation fs = f;
  fs.initial = an::DrawStart(f, o.radius_fraction, a.sample_seed);
  const an::SimulationResult r = an::Simulate(fs, s, o.simulate);
  Print(a.c, an::SampleJson(f, r, *fs.initial, a.sample_seed),
        "Formation: " + f.name + ", campaign sample seed " + std::to_string(a.sample_seed) + "\n" + r.FullReport());
  return r.status == an::SimulationStatus::kFailed ? 1 : 0;
}

int RunCampaign(const CampaignArgs& a) {
  // One World: this process alone, or every process of `mpirun -np K`
  // (apps/mpi_campaign.h). Each validates the input itself, before any split,
  // so all fail alike and rank 0 alone says why; each runs its share of the
  // sample indices; rank 0 merges the outcomes by index, runs the falsifier
  // and alone prints. The printed result is the same bytes for any K and
  // threads: the time, threads and processes go to stderr (TimingLine).
  World world;
  std::optional<Problem> problem;
  SpectrumResult s;
  an::CampaignOptions o;
  world.Agree([&] {
    // The campaign draws its own starts: the gains and gamma are required, the
    // file's p0 is not (the falsifier also tries it when the file gives one).
    problem.emplace(LoadProblem(a.c, Needs::kGains));
    o.samples = a.samples;
    o.seed = a.seed;
    o.threads = a.threads;
    o.radius_fraction = a.radius;
    o.falsify = !a.no_falsify;
    o.falsify_maxeval = a.falsify_evals;
    o.simulate.rtol = a.rtol;
    o.Validate();
    s = Assess(*problem, AssessOpts(a.c)).spectrum;
    if (!a.has_sample_seed) an::ValidateCampaign(problem->formation(), o);
  });
  if (a.has_sample_seed) return world.OnRankZero([&] { return RunSampleAlone(a, *problem, s, o); });
  const Formation& f = problem->formation();
  if (o.threads == 0) o.threads = DefaultThreads(Launch::FromEnvironment());
  // Progress on stderr when it is a terminal (apps/progress.h), on rank 0:
  // its samples with their rate and the time left, then the falsifier.
  const bool show = world.rank() == 0 && ProgressLine::Wanted(a.c.quiet);
  ProgressLine progress(a.c.command, show);
  progress.Phase("Monte Carlo samples");
  o.progress = [&progress](int done, int total) { progress.Count(done, total, "samples"); };
  const auto t_start = std::chrono::steady_clock::now();
  std::string mine;
  world.Agree([&] {
    mine = an::SerializeOutcomes(an::RunSamples(f, s, o, an::SampleShare(o.samples, world.rank(), world.size())));
  });
  const std::vector<std::string> parts = world.Gather(mine);
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  return world.OnRankZero([&] {
    std::vector<an::SampleOutcome> all;
    for (const std::string& part : parts)
      for (an::SampleOutcome& x : an::ParseOutcomes(part)) all.push_back(std::move(x));
    if (o.falsify) progress.Phase("NLopt falsifier of the peak-input bound");
    an::CampaignResult r = an::FinishCampaign(f, s, o, std::move(all));
    progress.Done();
    r.threads = o.threads;
    r.ranks = world.size();
    r.elapsed_s = elapsed;
    r.sims_per_second = elapsed > 0 ? o.samples / elapsed : 0;
    nlohmann::json j = r.ToJson();
    j["name"] = f.name;
    j["gains"] = contract::GainsJson(problem->gains);
    j["gamma"] = problem->gamma;
    Print(a.c, j, "Formation: " + f.name + "\n" + r.FullReport());
    if (a.timing || show) std::cerr << "bearing-cert campaign: " << r.TimingLine() << "\n";
    return r.falsifier.exceeded ? 1 : 0;
  });
}

}  // namespace

std::vector<Command> RegisterAnalysisCommands(CLI::App& app) {
  std::vector<Command> out;

  auto sim = std::make_shared<SimulateArgs>();
  CLI::App* simulate = app.add_subcommand(
      "simulate",
      "Simulate the prescribed-time law exactly up to and past t0+T and judge the paper's claims empirically");
  AddFile(simulate, sim->c);
  AddOverrides(simulate, sim->c);
  AddSimulateOptions(simulate, *sim, true);
  out.push_back({simulate, [sim]() { return RunSimulate(*sim); }});

  auto cmp = std::make_shared<CompareArgs>();
  CLI::App* compare = app.add_subcommand(
      "compare",
      "Prescribed-time law vs the exponential law [13] and a finite-time law [17] from starts at growing distance");
  AddFile(compare, cmp->sim.c);
  AddOverrides(compare, cmp->sim.c);
  AddSimulateOptions(compare, cmp->sim, false);
  compare->add_option("--alpha", cmp->alpha, "Exponent of the finite-time law, in (0, 1) (default 0.5)");
  compare->add_option("--gain", cmp->gain,
                      "Constant gain k of both baselines (default: the prescribed-time law's gain at t0, "
                      "a + b h/T, or a + b h/T_bar with T_bar)");
  compare
      ->add_option("--fractions", cmp->fractions,
                   "Starts at ||delta0|| = q (d*_min - gamma)/sqrt(n) for each q in (0, 1)")
      ->delimiter(',');
  out.push_back({compare, [cmp]() { return RunCompare(*cmp); }});

  auto cam = std::make_shared<CampaignArgs>();
  CLI::App* campaign = app.add_subcommand(
      "campaign",
      "Monte Carlo over admissible starts on all cores, plus an NLopt falsifier of the peak-input bound; under "
      "`mpirun -np K` (when built with MPI) the samples are split across the K processes and rank 0 prints");
  AddFile(campaign, cam->c);
  AddOverrides(campaign, cam->c);
  campaign->add_option("--samples", cam->samples, "Number of starts (default 100)");
  campaign->add_option("--seed", cam->seed, "Campaign seed (default 1)");
  campaign->add_option("--threads", cam->threads,
                       "Worker threads (default: all cores; under mpirun, per process: the cores it is bound to, "
                       "or its share of the machine's). The result does not depend on it");
  campaign->add_option("--radius", cam->radius,
                       "Starts within this fraction of the radius allowed by (7) (default 0.999)");
  campaign->add_option_function<std::uint64_t>(
      "--sample-seed",
      [cam](const std::uint64_t& v) {
        cam->sample_seed = v;
        cam->has_sample_seed = true;
      },
      "Simulate only the sample with this seed (as listed among the worst cases) and report it in full");
  campaign->add_flag("--no-falsify", cam->no_falsify, "Skip the NLopt falsifier");
  campaign->add_option("--falsify-evals", cam->falsify_evals, "Evaluations of the falsifier (default 200)");
  campaign->add_option("--rtol", cam->rtol, "Relative error per step of each sample (default 1e-9)");
  campaign->add_flag("--timing", cam->timing,
                     "Print the wall-clock time, simulations/s, threads and MPI processes on stderr (also shown "
                     "with the progress on a terminal); they are never in the result, which is the same bytes "
                     "(text and --json) for any --threads and any mpirun -np K");
  out.push_back({campaign, [cam]() { return RunCampaign(*cam); }});
  return out;
}

}  // namespace bearing_cert::apps
