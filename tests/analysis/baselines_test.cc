// analysis/baselines.h: the two baselines and the comparison from starts at
// growing distance (issue 4, deliverable 4).
#include <cmath>

#include <catch2/catch.hpp>

#include "analysis/baselines.h"
#include "lib/errors.h"
#include "lib/formation_io.h"
#include "lib/geometry.h"
#include "lib/spectrum.h"

namespace bc = bearing_cert;
namespace an = bearing_cert::analysis;

namespace {
bc::Formation Example(const char* name) { return bc::LoadFormation(std::string(BC_SOURCE_DIR) + "/examples/" + name); }
}  // namespace

TEST_CASE("Baselines: exponential is smooth and asymptotic, finite-time settles and is not C^1",
          "[analysis][baselines]") {
  const bc::Formation f = Example("cube.json");
  an::BaselineOptions o;
  o.crossing_levels = {1e-6};
  const an::LawRun e = an::SimulateBaseline(f, an::Law::kExponential, o);
  const an::LawRun ft = an::SimulateBaseline(f, an::Law::kFiniteTime, o);
  // Exponential: ‖u‖ and ‖du/dt‖ vanish like ‖δ‖ (ν = 1), never exactly 0.
  REQUIRE(e.nu_u);
  REQUIRE(e.nu_du);
  CHECK(*e.nu_u == Approx(1.0).margin(0.02));
  CHECK(*e.nu_du == Approx(1.0).margin(0.02));
  CHECK(!e.convergence_time);
  CHECK(e.c1 == std::optional<bool>(true));
  // Its rate in the tail is kλ_w: ln(‖δ0‖/1e-6)/(kλ_w) is a lower bound on the time.
  const bc::SpectrumResult s = bc::ComputeSpectrum(f);
  REQUIRE(e.crossing_times[0]);
  CHECK(*e.crossing_times[0] >= std::log(e.delta0 / 1e-6) / (e.gain * s.lambda_d2.value * 4.0));
  // Finite time with α = 1/2: ‖u‖ ~ ‖δ‖^α, ‖du/dt‖ ~ ‖δ‖^{2α−1} = O(1): du/dt jumps at settling.
  REQUIRE(ft.nu_u);
  REQUIRE(ft.nu_du);
  CHECK(*ft.nu_u == Approx(0.5).margin(0.02));
  CHECK(std::abs(*ft.nu_du) < 0.05);
  CHECK(ft.c1 == std::optional<bool>(false));
  REQUIRE(ft.convergence_time);
  CHECK(*ft.convergence_time < 1.0);
  // Both keep collision avoidance on this start.
  CHECK(e.min_distance > 0.5);
  CHECK(ft.min_distance > 0.5);
  an::BaselineOptions bad;
  bad.alpha = 1.0;
  CHECK_THROWS_AS(an::SimulateBaseline(f, an::Law::kFiniteTime, bad), bc::InputError);
}

TEST_CASE("Compare: prescribed-time convergence at t0+T from every start, the others depend on it",
          "[analysis][baselines][compare]") {
  const bc::Formation f = Example("cube.json");
  const bc::SpectrumResult s = bc::ComputeSpectrum(f);
  an::CompareOptions o;
  o.fractions = {0.01, 0.9};
  const an::CompareResult r = an::Compare(f, s, o);
  REQUIRE(r.starts.size() == 3);  // file start + 2
  for (size_t i = 1; i < r.starts.size(); ++i) CHECK(r.starts[i].delta0 > r.starts[i - 1].delta0);
  for (const an::CompareStart& st : r.starts) {
    REQUIRE(st.runs.size() == 3);
    CHECK(st.runs[0].law == an::Law::kPrescribedTime);
    REQUIRE(st.runs[0].convergence_time);
    CHECK(*st.runs[0].convergence_time == 4.0);
    REQUIRE(st.runs[0].crossing_times[1]);
    CHECK(*st.runs[0].crossing_times[1] < 4.0);
  }
  auto holds = [&](const char* name) {
    for (const an::Judgement& j : r.judgements)
      if (j.name == name) return j.holds;
    return std::optional<bool>();
  };
  CHECK(holds("prescribed_time_independent") == std::optional<bool>(true));
  CHECK(holds("exponential_time_grows") == std::optional<bool>(true));
  CHECK(holds("finite_time_grows") == std::optional<bool>(true));
  const nlohmann::json j = r.ToJson();
  CHECK(j["starts"].size() == 3);
  CHECK(j.dump().find("NaN") == std::string::npos);
}

TEST_CASE("Baselines start with the prescribed-time law's gain at t0, also under schedule (23)",
          "[analysis][baselines][regression]") {
  // Regression: SimulateBaseline used a + b h/T while FromSimulation reported
  // a + b h/T_bar, so with T_bar set the compared laws did not start with the
  // same gain. Both are Schedule::initial_gain, a + b h/H with H = T or T_bar.
  bc::Formation f = Example("cube.json");
  bc::Gains g = bc::ResolveGains(f);
  for (const std::optional<double> t_bar : {std::optional<double>(), std::optional<double>(1.5 * g.T)}) {
    g.T_bar = t_bar;
    f.gains.T_bar = t_bar;
    REQUIRE(bc::ResolveGains(f).T_bar == t_bar);
    const double want = g.a + g.b * g.h / (t_bar ? *t_bar : g.T);
    INFO("T_bar " << (t_bar ? *t_bar : 0.0));
    CHECK(an::BaselineGain(g) == want);
    an::BaselineOptions bo;
    bo.t_max_factor = 2;
    CHECK(an::SimulateBaseline(f, an::Law::kExponential, bo).gain == want);
    CHECK(an::SimulateBaseline(f, an::Law::kFiniteTime, bo).gain == want);
    an::SimulateOptions so;
    so.record = false;
    so.post_time = 0;
    const an::SimulationResult r = an::Simulate(f, bc::ComputeSpectrum(f), so);
    CHECK(an::FromSimulation(r, {}).gain == want);
    // An explicit gain is used as given.
    bo.gain = 3.25;
    CHECK(an::SimulateBaseline(f, an::Law::kExponential, bo).gain == 3.25);
  }
}
