// Cost and tightness of the trajectory certificate (issue 19, "Speed and
// size"): a plain program with its own main() (bench/CMakeLists.txt links it
// like every bench_*.cc, Google Benchmark unused). Prints markdown tables on
// stdout (or one JSON object with --json). Timing is reported, never asserted.
//
//   bench_prove [--sizes 10,20,50] [--repeats R] [--json]
//
// Cases:
//  - six_robots: examples/six_robots.json as written (leader-follower,
//    schedule (23)); tightness of ‖δ(t0+T)‖ and of the minimum distance
//    against the simulation of the same run (the reference values
//    0.0138851 and 0.594982 are printed beside).
//  - cube: examples/cube.json with its file gains (b = 5) and with b = 1.
//  - random 3D formations, for each n of --sizes: bench::RandomFormation3D(n,
//    6, 42 + n), start p* + uniform noise of ±5 % of d*_min on each moving
//    coordinate (seed 7 + n), h = 2, T = 10, a = 0.5, γ = d*_min / 2; in two
//    variants: leaderless under schedule (3) with b = 3/(h λ_{d+2}(B*_w)) (b h λ
//    = 3, above both sharp thresholds), and agents 0, 1, 2 as leaders (on their
//    targets) under (23) with T̄ = 1.05 T and b = 1.5/(h λ_min((B*_w)_ff)) (the
//    tube integrates up to t0 + T there, where the gain is largest: a larger
//    b h λ makes it stiffer, with many more steps).
//
// Per case, R runs (default 3; a case whose first run of ProveTrajectory takes
// more than 5 s runs once unless --repeats is given), medians of the
// std::chrono::steady_clock wall time of:
//  - prove: ProveTrajectory(f, cert) alone (default TrajectoryOptions);
//  - certify: ComputeSpectrum + Certify, the condition certificate prove takes
//    as input (reported, not included in prove);
//  - simulate: analysis::Simulate to t0 + T only (no output rows, no post-T
//    phase), the floating-point simulation of the same case;
//  ratio = median prove / median simulate, of the same run.
#include <algorithm>
#include <chrono>
#include <cfenv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <optional>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "analysis/simulate.h"
#include "bench/plain_bench.h"
#include "bench/random_formation.h"
#include "lib/formation_io.h"
#include "lib/spectrum.h"
#include "verify/certify.h"
#include "verify/trajectory.h"

#ifndef BC_SOURCE_DIR
#define BC_SOURCE_DIR "."
#endif

using namespace bearing_cert;
using nlohmann::json;

namespace {

using bench::Fmt;
using bench::Median;
using bench::Secs;
using bench::Time;

// The floating-point figures for the six robots (the simulation of this
// run is the comparison; these are printed beside it).
constexpr double kSixDeltaAtT = 0.0138851, kSixMinDistance = 0.594982;

struct Args {
  std::vector<int> sizes{10, 20, 50};
  std::optional<int> repeats;
  bool json = false;
};

const char* const kHelp =
    "bench_prove: wall time and tightness of the trajectory certificate (ProveTrajectory) on\n"
    "examples/six_robots.json, examples/cube.json (b = 5 and b = 1) and random 3D formations,\n"
    "against the floating-point simulation of the same case; markdown tables on stdout.\n"
    "\n"
    "  --sizes N1,N2,...   agent counts of the random 3D formations (default 10,20,50)\n"
    "  --repeats R         runs per case, medians reported (default 3; a case whose first\n"
    "                      prove takes more than 5 s runs once unless --repeats is given)\n"
    "  --json              one JSON object on stdout instead of the tables\n"
    "  --help              this text\n";

[[noreturn]] void Usage(const std::string& what) { bench::Usage("bench_prove", what); }

Args ParseArgs(int argc, char** argv) {
  Args a;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    auto value = [&](const char* flag) -> std::string {
      if (i + 1 >= argc) Usage(std::string(flag) + " needs a value");
      return argv[++i];
    };
    if (arg == "--help" || arg == "-h") {
      std::fputs(kHelp, stdout);
      std::exit(0);
    } else if (arg == "--sizes") {
      a.sizes = bench::ParseSizes("bench_prove", value("--sizes"), 4);  // three leaders and a follower
    } else if (arg == "--repeats") {
      a.repeats = bench::PositiveInt("bench_prove", value("--repeats"), "--repeats", 1000);
    } else if (arg == "--json") {
      a.json = true;
    } else {
      Usage("unknown argument '" + arg + "'");
    }
  }
  return a;
}

struct Case {
  std::string name, family;  ///< family: "random_leaderless", "random_leaders" or "example"
  Formation f;
};

double MinPairDistance(const Formation& f) {
  double best = INFINITY;
  for (int i = 0; i < f.n(); ++i)
    for (int j = i + 1; j < f.n(); ++j)
      best = std::min(best, (f.target.segment(f.d * i, f.d) - f.target.segment(f.d * j, f.d)).norm());
  return best;
}

// The random case of the header comment.
Case RandomCase(int n, bool leaders) {
  Formation f = bench::RandomFormation3D(n, 6, 42 + static_cast<unsigned>(n));
  if (leaders) f.leaders = {0, 1, 2};
  const double dmin = MinPairDistance(f);
  std::mt19937_64 rng(7 + static_cast<unsigned>(n));
  std::uniform_real_distribution<double> u(-0.05 * dmin, 0.05 * dmin);
  VecX p0 = f.target;
  const std::vector<bool> leader = f.leader_mask();
  for (int i = 0; i < f.n(); ++i)
    if (!leader[i])
      for (int k = 0; k < f.d; ++k) p0[f.d * i + k] += u(rng);
  f.initial = p0;
  const SpectrumResult s = ComputeSpectrum(f);
  const double lambda = leaders ? s.lambda_w_ff.value : s.lambda_w.value;
  const double h = 2, T = 10;
  f.gains.a = 0.5;
  f.gains.h = h;
  f.gains.T = T;
  f.gains.b = (leaders ? 1.5 : 3) / (h * lambda);
  if (leaders) f.gains.T_bar = 1.05 * T;
  f.gamma = dmin / 2;
  f.name = "random 3D n = " + std::to_string(n) + (leaders ? ", 3 leaders, (23)" : ", leaderless, (3)");
  return {(leaders ? "random_leaders_n" : "random_leaderless_n") + std::to_string(n),
          leaders ? "random_leaders" : "random_leaderless", f};
}

std::vector<Case> Cases(const Args& a) {
  std::vector<Case> cases;
  const std::string dir = std::string(BC_SOURCE_DIR) + "/examples/";
  cases.push_back({"six_robots", "example", LoadFormation(dir + "six_robots.json")});
  Formation cube = LoadFormation(dir + "cube.json");
  cases.push_back({"cube", "example", cube});
  cube.gains.b = 1;
  cases.push_back({"cube_b1", "example", cube});
  for (bool leaders : {false, true})
    for (int n : a.sizes) cases.push_back(RandomCase(n, leaders));
  return cases;
}

/// Everything measured for one case.
struct Measured {
  std::vector<double> prove, certify, simulate;
  TrajectoryCertificate cert;      ///< of the last run
  analysis::SimulationResult sim;  ///< of the last run
  int dn = 0;
};

Measured Measure(const Case& c, const std::optional<int>& repeats) {
  Measured m;
  m.dn = c.f.d * c.f.n();
  analysis::SimulateOptions so;
  so.record = false;
  so.post_time = 0;
  int runs = repeats ? *repeats : 3;
  for (int r = 0; r < runs; ++r) {
    SpectrumResult spectrum;
    CertifyResult cert;
    m.certify.push_back(Time([&] {
      spectrum = ComputeSpectrum(c.f);
      cert = Certify(c.f, spectrum);
    }));
    const int mode = std::fegetround();
    m.prove.push_back(Time([&] { m.cert = ProveTrajectory(c.f, cert); }));
    // A certificate must leave the caller's rounding mode as it found it (the
    // simulation timed next, and every number printed, depend on it).
    if (std::fegetround() != mode) {
      std::fprintf(stderr, "bench_prove: %s: ProveTrajectory left the rounding mode changed (%d -> %d); restored\n",
                   c.name.c_str(), mode, std::fegetround());
      std::fesetround(mode);
    }
    m.simulate.push_back(Time([&] { m.sim = analysis::Simulate(c.f, spectrum, so); }));
    std::fprintf(stderr, "bench_prove: %s run %d/%d: prove %.4g s (%ld steps, %s), certify %.4g s, simulate %.4g s\n",
                 c.name.c_str(), r + 1, runs, m.prove.back(), m.cert.steps, m.cert.stop_reason.c_str(),
                 m.certify.back(), m.simulate.back());
    if (r == 0 && !repeats && m.prove.back() > 5) runs = 1;
  }
  return m;
}

std::string Range(const TubeValue& v) {
  if (!v.certified) return "not certified";
  return FormatInterval(v.range);  // outward: the printed interval still encloses
}

std::string ClaimVerdict(const TrajectoryCertificate& c, const char* name) {
  const TrajectoryClaim* k = c.Find(name);
  return k ? ToString(k->verdict) : "—";
}

json ToJson(const TubeValue& v) {
  return {{"value", v.value}, {"lower", v.range.lower()}, {"upper", v.range.upper()}, {"certified", v.certified}};
}

// The targets (a benchmark's, never a test's).
std::optional<double> Target(const Case& c) {
  if (c.name == "six_robots") return 1.0;
  if (c.name == "cube" || c.name == "cube_b1") return 2.0;
  if (c.family != "example" && c.f.n() == 50) return 60.0;
  return std::nullopt;
}

// Least-squares slope of ln y against ln x (the exponent of y ~ x^k).
std::optional<double> LogLogSlope(const std::vector<std::pair<double, double>>& xy) {
  if (xy.size() < 2) return std::nullopt;
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (const auto& [x, y] : xy) {
    const double lx = std::log(x), ly = std::log(y);
    sx += lx;
    sy += ly;
    sxx += lx * lx;
    sxy += lx * ly;
  }
  const double k = static_cast<double>(xy.size());
  const double den = k * sxx - sx * sx;
  if (!(std::abs(den) > 0)) return std::nullopt;
  return (k * sxy - sx * sy) / den;
}

}  // namespace

int main(int argc, char** argv) {
  const Args args = ParseArgs(argc, argv);
  char date[32];
  const std::time_t now = std::time(nullptr);
  std::strftime(date, sizeof date, "%Y-%m-%d %H:%M UTC", std::gmtime(&now));
  double load[3] = {NAN, NAN, NAN};
  if (std::FILE* fl = std::fopen("/proc/loadavg", "r")) {
    if (std::fscanf(fl, "%lf %lf %lf", &load[0], &load[1], &load[2]) != 3) load[0] = NAN;
    std::fclose(fl);
  }
  const std::vector<Case> cases = Cases(args);
  std::vector<Measured> results;
  for (const Case& c : cases) results.push_back(Measure(c, args.repeats));

  json out;
  out["date"] = date;
  out["nproc"] = std::thread::hardware_concurrency();
  out["load_average_at_start"] = {load[0], load[1], load[2]};
  out["cases"] = json::array();
  for (size_t k = 0; k < cases.size(); ++k) {
    const Case& c = cases[k];
    const Measured& m = results[k];
    const TrajectoryCertificate& t = m.cert;
    json j;
    j["name"] = c.name;
    j["n"] = c.f.n();
    j["dn"] = m.dn;
    j["leaders"] = c.f.leaders.size();
    j["schedule"] = c.f.gains.T_bar ? "(23)" : "(3)";
    j["b"] = *c.f.gains.b;
    j["runs"] = m.prove.size();
    j["prove_seconds"] = Median(m.prove);
    j["certify_seconds"] = Median(m.certify);
    j["simulate_seconds"] = Median(m.simulate);
    j["ratio"] = Median(m.prove) / Median(m.simulate);
    j["steps"] = t.steps;
    j["simulation_steps"] = m.sim.steps;
    j["completed"] = t.completed;
    j["stop_reason"] = t.stop_reason;
    j["retargeted"] = t.retargeted;
    j["conclusion"] = ToString(t.conclusion);
    for (const TrajectoryClaim& cl : t.claims) j["claims"][cl.name] = ToString(cl.verdict);
    j["min_distance"] = ToJson(t.min_distance);
    j["peak_input"] = ToJson(t.peak_input);
    j["delta_at_T"] = ToJson(t.delta_at_T);
    if (t.basin.entered) j["basin"] = {{"s", t.basin.s}, {"radius_upper", t.basin.radius.upper()}};
    j["simulated_delta_at_T"] = m.sim.delta_final;
    j["simulated_min_distance"] = m.sim.min_distance;
    if (const auto target = Target(c)) j["target_seconds"] = *target;
    out["cases"].push_back(j);
  }
  // Cost against n, per random family: the exponent k of prove ~ n^k.
  for (const char* family : {"random_leaderless", "random_leaders"}) {
    std::vector<std::pair<double, double>> prove, sim;
    for (size_t k = 0; k < cases.size(); ++k)
      if (cases[k].family == family) {
        prove.emplace_back(cases[k].f.n(), Median(results[k].prove));
        sim.emplace_back(cases[k].f.n(), Median(results[k].simulate));
      }
    const auto kp = LogLogSlope(prove), ks = LogLogSlope(sim);
    out["growth"][family] = {{"prove_exponent", kp ? json(*kp) : json(nullptr)},
                             {"simulate_exponent", ks ? json(*ks) : json(nullptr)}};
  }
  if (args.json) {
    std::printf("%s\n", out.dump(2).c_str());
    return 0;
  }

  std::printf(
      "Trajectory certificate (ProveTrajectory, default options), %s, nproc = %u, load average at start %.2f; "
      "medians of R runs; prove excludes the certify step (ComputeSpectrum + Certify), reported beside; simulate = "
      "analysis::Simulate to t0 + T, no rows; ratio = prove / simulate (same run).\n\n",
      date, std::thread::hardware_concurrency(), load[0]);
  std::printf(
      "| case | n | dn | schedule | R | prove s | target s | certify s | simulate s | ratio | tube steps | sim steps | "
      "completed | collision_avoided | converges | input_bounded | input_c1 | min distance | ‖δ(t0+T)‖ or basin |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (size_t k = 0; k < cases.size(); ++k) {
    const Case& c = cases[k];
    const Measured& m = results[k];
    const TrajectoryCertificate& t = m.cert;
    const auto target = Target(c);
    std::string end = c.f.gains.T_bar ? Range(t.delta_at_T)
                      : t.basin.entered
                          ? "basin at s = " + Fmt("%.3g", t.basin.s) + ", r ≤ " + Fmt("%.3g", t.basin.radius.upper())
                          : "no basin";
    std::printf(
        "| %s | %d | %d | %s%s | %zu | %s | %s | %s | %s | %s | %ld | %ld | %s | %s | %s | %s | %s | %s | %s |\n",
        c.name.c_str(), c.f.n(), m.dn, c.f.gains.T_bar ? "(23)" : "(3)",
        c.f.leaders.empty() ? ", leaderless" : (", " + std::to_string(c.f.leaders.size()) + " leaders").c_str(),
        m.prove.size(), Secs(Median(m.prove)).c_str(), target ? Secs(*target).c_str() : "—",
        Secs(Median(m.certify)).c_str(), Secs(Median(m.simulate)).c_str(),
        Fmt("%.3g", Median(m.prove) / Median(m.simulate)).c_str(), t.steps, m.sim.steps,
        t.completed ? "yes" : ("no: " + t.stop_reason).c_str(), ClaimVerdict(t, "collision_avoided").c_str(),
        ClaimVerdict(t, "converges").c_str(), ClaimVerdict(t, "input_bounded").c_str(),
        ClaimVerdict(t, "input_c1").c_str(), Range(t.min_distance).c_str(), end.c_str());
  }
  // Tightness on the six robots.
  for (size_t k = 0; k < cases.size(); ++k) {
    if (cases[k].name != "six_robots") continue;
    const TrajectoryCertificate& t = results[k].cert;
    const analysis::SimulationResult& sim = results[k].sim;
    std::printf("\nTightness on six_robots (simulation of this run; the issue's figures in brackets):\n\n");
    std::printf("| quantity | certified enclosure | simulated | relative | issue's target |\n|---|---|---|---|---|\n");
    std::printf(
        "| ‖δ(t0+T)‖ | %s | %.6g [%.6g] | upper end %s above the simulation, width %s | upper within 10 %% |\n",
        Range(t.delta_at_T).c_str(), sim.delta_final, kSixDeltaAtT,
        t.delta_at_T.certified
            ? Fmt("%.3g %%", 100 * (t.delta_at_T.range.upper() - sim.delta_final) / sim.delta_final).c_str()
            : "—",
        t.delta_at_T.certified
            ? Fmt("%.3g %%", 100 * (t.delta_at_T.range.upper() - t.delta_at_T.range.lower()) / sim.delta_final).c_str()
            : "—");
    std::printf("| min distance | %s | %.6g [%.6g] | lower end %s below the simulation | within 1 %% |\n",
                Range(t.min_distance).c_str(), sim.min_distance, kSixMinDistance,
                t.min_distance.certified
                    ? Fmt("%.3g %%", 100 * (sim.min_distance - t.min_distance.range.lower()) / sim.min_distance).c_str()
                    : "—");
  }
  std::printf("\nGrowth with n (least-squares exponent k of time ~ n^k over the random sizes):\n\n");
  std::printf("| family | prove k | simulate k |\n|---|---|---|\n");
  for (const char* family : {"random_leaderless", "random_leaders"}) {
    const json& g = out["growth"][family];
    std::printf("| %s | %s | %s |\n", family,
                g["prove_exponent"].is_number() ? Fmt("%.2f", g["prove_exponent"].get<double>()).c_str() : "—",
                g["simulate_exponent"].is_number() ? Fmt("%.2f", g["simulate_exponent"].get<double>()).c_str() : "—");
  }
  return 0;
}
