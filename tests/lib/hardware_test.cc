// Tests of lib/hardware.h (docs/theory.md §7): the unicycle hand-point and
// wheel-speed maps against hand computations, the sampled-data gain limit
// against a direct simulation of the discretised linear system (a scalar mode
// and the weighted bearing Laplacian of examples/six_robots.json), the noise
// feedback bounds, the final-error envelope and RobotProfile::delay_samples.
#include "lib/hardware.h"

#include <algorithm>
#include <cmath>
#include <deque>
#include <random>
#include <vector>

#include <Eigen/Dense>
#include <catch2/catch.hpp>

#include "lib/bearing_laplacian.h"
#include "lib/formation_io.h"
#include "lib/robot_profile.h"

using namespace bearing_cert;
namespace hw = bearing_cert::hardware;

namespace {

RobotProfile Unicycle(double look_ahead, double wheel_track) {
  RobotProfile p;
  p.model = RobotModel::kUnicycle;
  p.look_ahead = look_ahead;
  p.wheel_track = wheel_track;
  p.max_wheel_speed = 1;
  p.control_rate = 80;
  p.T = 1;
  return p;
}

struct HandCase {
  double ux, uy, phi, l, W;
  double v, omega, left, right;  // by hand
};

// max |x| over a history.
double MaxAbs(const std::deque<double>& h) {
  double m = 0;
  for (double x : h) m = std::max(m, std::abs(x));
  return m;
}

// Runs x_{k+1} = x_k − q_k x_{k−D} for `steps` steps from the history `start`
// (oldest first, D + 1 values), q_k = q(k); returns the last D + 1 values
// (early, once |x| passes 1e100).
template <typename Q>
std::deque<double> RunScalar(std::deque<double> h, long steps, Q&& q) {
  for (long k = 0; k < steps; ++k) {
    const double next = h.back() - q(k) * h.front();
    h.pop_front();
    h.push_back(next);
    if (!(std::abs(next) < 1e100)) break;  // diverged: stop before inf − inf gives NaN
  }
  return h;
}

std::deque<double> RandomHistory(int D, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1, 1);
  std::deque<double> h;
  for (int k = 0; k <= D; ++k) h.push_back(u(rng));
  h.back() = 1;  // never all tiny
  return h;
}

// The companion matrix of x_{k+1} = x_k − q x_{k−D} on (x_k, x_{k−1}, ..., x_{k−D}).
Eigen::MatrixXd Companion(int D, double q) {
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(D + 1, D + 1);
  a(0, 0) += 1;
  a(0, D) -= q;
  for (int i = 1; i <= D; ++i) a(i, i - 1) = 1;
  return a;
}

double SpectralRadius(const Eigen::MatrixXd& m) { return m.eigenvalues().cwiseAbs().maxCoeff(); }

// The matrix recursion δ_{k+1} = δ_k − c_k B δ_{k−D}: returns max ‖δ‖ over the
// last D + 1 samples after `steps` steps (early, once ‖δ‖ passes 1e100).
template <typename C>
double RunMatrix(const MatX& B, int D, long steps, std::mt19937_64& rng, C&& c) {
  std::normal_distribution<double> g(0, 1);
  std::deque<VecX> h;
  for (int k = 0; k <= D; ++k) {
    VecX x(B.rows());
    for (Eigen::Index r = 0; r < x.size(); ++r) x[r] = g(rng);
    h.push_back(x / x.norm());  // ‖δ‖ = 1 at every start sample
  }
  for (long k = 0; k < steps; ++k) {
    VecX next = h.back() - c(k) * (B * h.front());
    const bool diverged = !(next.norm() < 1e100);
    h.pop_front();
    h.push_back(std::move(next));
    if (diverged) break;  // stop before inf − inf gives NaN
  }
  double m = 0;
  for (const VecX& x : h) m = std::max(m, x.norm());
  return m;
}

}  // namespace

TEST_CASE("hand point and wheel speeds agree with hand computations", "[hardware]") {
  const double r3 = std::sqrt(3.0);
  const std::vector<HandCase> cases{
      // φ = 0: v = ux = 0.1, ω = uy/ℓ = 0.2/0.05 = 4; ωW/2 = 4·0.04 = 0.16:
      // wheels 0.1 − 0.16 = −0.06 and 0.1 + 0.16 = 0.26.
      {0.1, 0.2, 0, 0.05, 0.08, 0.1, 4, -0.06, 0.26},
      // φ = π/2 (cos 0, sin 1): v = uy = −0.4, ω = −ux/ℓ = −0.3/0.1 = −3; ωW/2 = −3·0.1 = −0.3:
      // wheels −0.4 + 0.3 = −0.1 and −0.4 − 0.3 = −0.7.
      {0.3, -0.4, M_PI / 2, 0.1, 0.2, -0.4, -3, -0.1, -0.7},
      // φ = π/3 (cos 1/2, sin √3/2), u = (1, 0): v = 1/2, ω = −(√3/2)/0.5 = −√3; ωW/2 = −√3/2:
      // wheels 1/2 + √3/2 ≈ 1.3660254 and 1/2 − √3/2 ≈ −0.3660254.
      {1, 0, M_PI / 3, 0.5, 1, 0.5, -r3, 0.5 + r3 / 2, 0.5 - r3 / 2},
      // φ = π (cos −1, sin 0): v = −ux = −0.2, ω = −uy/ℓ = −0.1/0.05 = −2; ωW/2 = −2·0.04 = −0.08:
      // wheels −0.2 + 0.08 = −0.12 and −0.2 − 0.08 = −0.28.
      {0.2, 0.1, M_PI, 0.05, 0.08, -0.2, -2, -0.12, -0.28},
      // φ = −π/4 (cos √2/2, sin −√2/2), u = (1, 1): v = √2/2 − √2/2 = 0, ω = (√2/2 + √2/2)/1 = √2;
      // W = 2: ωW/2 = √2: wheels −√2 and √2 (turning on the spot).
      {1, 1, -M_PI / 4, 1, 2, 0, std::sqrt(2.0), -std::sqrt(2.0), std::sqrt(2.0)},
  };
  for (const HandCase& c : cases) {
    INFO("u = (" << c.ux << ", " << c.uy << "), phi = " << c.phi << ", l = " << c.l << ", W = " << c.W);
    const auto [v, omega] = hw::HandPointToUnicycle<double>(c.ux, c.uy, c.phi, c.l);
    CHECK(v == Approx(c.v).margin(1e-15));
    CHECK(omega == Approx(c.omega).margin(1e-14));
    const auto [left, right] = hw::WheelSpeeds<double>(v, omega, c.W);
    CHECK(left == Approx(c.left).margin(1e-14));
    CHECK(right == Approx(c.right).margin(1e-14));
    // The wheel limit of §7 holds here too.
    const double factor = hw::WheelFactor<double>(Unicycle(c.l, c.W));
    CHECK(std::max(std::abs(left), std::abs(right)) <= std::hypot(c.ux, c.uy) * factor * (1 + 1e-15));
  }
}

TEST_CASE("the hand point moves with velocity u exactly", "[hardware]") {
  std::mt19937_64 rng(20240611);
  std::uniform_real_distribution<double> U(-3, 3), Phi(-4 * M_PI, 4 * M_PI), L(0.01, 2);
  for (int trial = 0; trial < 2000; ++trial) {
    const double ux = U(rng), uy = U(rng), phi = Phi(rng), l = trial % 7 == 0 ? -L(rng) : L(rng);
    const auto [v, w] = hw::HandPointToUnicycle<double>(ux, uy, phi, l);
    // ṗ_h = (v cos φ − ℓ ω sin φ, v sin φ + ℓ ω cos φ).
    const double px = v * std::cos(phi) - l * w * std::sin(phi);
    const double py = v * std::sin(phi) + l * w * std::cos(phi);
    INFO("u = (" << ux << ", " << uy << "), phi = " << phi << ", l = " << l);
    CHECK(px == Approx(ux).margin(1e-14));
    CHECK(py == Approx(uy).margin(1e-14));
  }
}

TEST_CASE("WheelFactor bounds the wheel speeds per unit ||u|| and is attained", "[hardware]") {
  RobotProfile si;
  si.model = RobotModel::kSingleIntegrator;
  CHECK(hw::WheelFactor<double>(si) == 1.0);
  // W/(2ℓ) = 0.08/0.1 = 0.8: factor sqrt(1 + 0.64) = sqrt(1.64).
  CHECK(hw::WheelFactor<double>(Unicycle(0.05, 0.08)) == Approx(std::sqrt(1.64)).epsilon(1e-15));
  // W/(2ℓ) = 1: sqrt 2.
  CHECK(hw::WheelFactor<double>(Unicycle(0.5, 1)) == Approx(std::sqrt(2.0)).epsilon(1e-15));

  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> U(-2, 2), Phi(-M_PI, M_PI), L(0.01, 1), W(0.01, 1);
  for (int trial = 0; trial < 200; ++trial) {
    const double l = L(rng), wt = W(rng);
    const RobotProfile p = Unicycle(l, wt);
    const double factor = hw::WheelFactor<double>(p);
    const double ux = U(rng), uy = U(rng), norm = std::hypot(ux, uy);
    INFO("l = " << l << ", W = " << wt << ", u = (" << ux << ", " << uy << ")");
    auto wheels_max = [&](double phi) {
      const auto [v, w] = hw::HandPointToUnicycle<double>(ux, uy, phi, l);
      const auto [left, right] = hw::WheelSpeeds<double>(v, w, wt);
      return std::max(std::abs(left), std::abs(right));
    };
    for (int k = 0; k < 50; ++k) CHECK(wheels_max(Phi(rng)) <= norm * factor * (1 + 1e-14));
    // The sup over a fine grid of headings reaches the factor.
    double sup = 0;
    const int grid = 200000;
    for (int k = 0; k < grid; ++k) sup = std::max(sup, wheels_max(-M_PI + 2 * M_PI * k / grid));
    CHECK(sup <= norm * factor * (1 + 1e-14));
    CHECK(sup >= norm * factor * (1 - 1e-6));
  }
}

TEST_CASE("SampledGainLimit and the Levin-May limit: values", "[hardware]") {
  CHECK(hw::SampledGainLimit<double>(0) == 2.0);
  CHECK(hw::SampledGainLimit<double>(1) == 1.0);
  CHECK(hw::SampledGainLimit<double>(2) == 0.5);
  CHECK(hw::SampledGainLimit<double>(4) == 0.25);
  CHECK(hw::LevinMayLimit(0) == 2.0);
  CHECK(hw::LevinMayLimit(1) == Approx(1.0).epsilon(1e-15));                       // 2 cos(π/3)
  CHECK(hw::LevinMayLimit(2) == Approx((std::sqrt(5.0) - 1) / 2).epsilon(1e-15));  // 2 cos(2π/5) ≈ 0.618
  CHECK(hw::LevinMayLimit(2) == Approx(0.618034).epsilon(1e-6));
  // (b) the sufficient limit never exceeds the exact constant-gain limit.
  for (int D = 0; D <= 50; ++D) {
    INFO("D = " << D);
    CHECK(hw::SampledGainLimit<double>(D) <= hw::LevinMayLimit(D) * (1 + 1e-15));
    // ... and the exact limit decreases with the delay.
    if (D > 0) CHECK(hw::LevinMayLimit(D) < hw::LevinMayLimit(D - 1));
  }
}

TEST_CASE("SampledGainLimit is sufficient for time-varying gains: a direct simulation", "[hardware]") {
  const long steps = 100000;
  for (int D = 0; D <= 4; ++D) {
    const double qbar = 0.999 * hw::SampledGainLimit<double>(D);
    INFO("D = " << D << ", qbar = " << qbar);
    std::mt19937_64 rng(1000 + D);
    std::uniform_real_distribution<double> Q(0.01 * qbar, qbar);
    std::bernoulli_distribution coin(0.7);
    std::uniform_int_distribution<int> run(1, 40);
    // Constant q = q̄.
    {
      const std::deque<double> h0 = RandomHistory(D, rng);
      const std::deque<double> h = RunScalar(h0, steps, [&](long) { return qbar; });
      CHECK(MaxAbs(h) < 1e-6 * MaxAbs(h0));
    }
    for (int trial = 0; trial < 60; ++trial) {
      INFO("trial " << trial);
      const std::deque<double> h0 = RandomHistory(D, rng);
      std::vector<double> q(steps);
      if (trial % 3 == 0) {  // i.i.d. uniform in [0.01 q̄, q̄]
        for (double& x : q) x = Q(rng);
      } else if (trial % 3 == 1) {  // bang-bang between the ends
        for (double& x : q) x = coin(rng) ? qbar : 0.01 * qbar;
      } else {  // piecewise constant, random run lengths
        for (long k = 0; k < steps;) {
          const double x = Q(rng);
          for (int r = run(rng); r > 0 && k < steps; --r) q[k++] = x;
        }
      }
      const std::deque<double> h = RunScalar(h0, steps, [&](long k) { return q[k]; });
      CHECK(MaxAbs(h) < 1e-6 * MaxAbs(h0));
    }
  }
}

TEST_CASE("SampledGainLimit: every periodic switching between 0.01 qbar and qbar contracts", "[hardware]") {
  // The joint spectral radius of {A(q) : q ∈ [q_lo, q̄]} is that of its two ends
  // (A is affine in q); a periodic product with spectral radius >= 1 would be a
  // time-varying sequence that does not decay.
  for (int D = 0; D <= 4; ++D) {
    const double qbar = 0.999 * hw::SampledGainLimit<double>(D);
    const Eigen::MatrixXd lo = Companion(D, 0.01 * qbar), hi = Companion(D, qbar);
    double worst = 0;
    for (int period = 1; period <= 12; ++period)
      for (unsigned mask = 0; mask < (1u << period); ++mask) {
        Eigen::MatrixXd p = Eigen::MatrixXd::Identity(D + 1, D + 1);
        for (int k = 0; k < period; ++k) p = (((mask >> k) & 1u) ? hi : lo) * p;
        worst = std::max(worst, std::pow(SpectralRadius(p), 1.0 / period));
      }
    INFO("D = " << D << ": worst rate per step " << worst);
    CHECK(worst < 1);
  }
}

TEST_CASE("the Levin-May limit is the boundary for a constant gain: a direct simulation", "[hardware]") {
  const long steps = 60000;
  for (int D = 0; D <= 4; ++D) {
    const double lm = hw::LevinMayLimit(D);
    INFO("D = " << D << ", Levin-May limit " << lm);
    std::mt19937_64 rng(2000 + D);
    for (int trial = 0; trial < 5; ++trial) {
      const std::deque<double> h0 = RandomHistory(D, rng);
      const std::deque<double> inside = RunScalar(h0, steps, [&](long) { return 0.99 * lm; });
      CHECK(MaxAbs(inside) < 1e-6 * MaxAbs(h0));
      const std::deque<double> outside = RunScalar(h0, steps, [&](long) { return 1.01 * lm; });
      CHECK(MaxAbs(outside) > 1e6 * MaxAbs(h0));
    }
    // The same by the companion matrix's spectral radius.
    CHECK(SpectralRadius(Companion(D, 0.99 * lm)) < 1);
    CHECK(SpectralRadius(Companion(D, 1.01 * lm)) > 1);
  }
}

TEST_CASE("the sampled-data limit on the weighted bearing Laplacian of six_robots", "[hardware]") {
  const Formation f = LoadFormation(BC_SOURCE_DIR "/examples/six_robots.json");
  const int d = f.d;
  const MatX Bw = BearingLaplacianDense<double>(d, f.target, f.edges, Weighting::kInverseLength);
  // The same matrix by hand: blocks P_{g*}/‖e*‖.
  MatX byhand = MatX::Zero(Bw.rows(), Bw.cols());
  for (const Edge& e : f.edges) {
    const VecX v = f.target.segment(e.j * d, d) - f.target.segment(e.i * d, d);
    const MatX P = (MatX::Identity(d, d) - v * v.transpose() / v.squaredNorm()) / v.norm();
    byhand.block(e.i * d, e.i * d, d, d) += P;
    byhand.block(e.j * d, e.j * d, d, d) += P;
    byhand.block(e.i * d, e.j * d, d, d) -= P;
    byhand.block(e.j * d, e.i * d, d, d) -= P;
  }
  CHECK((Bw - byhand).cwiseAbs().maxCoeff() <= 1e-14);
  const MatX B = PrincipalSubmatrix<double>(Bw, f.follower_coordinates());
  REQUIRE(B.rows() == 8);  // four followers in the plane
  Eigen::SelfAdjointEigenSolver<MatX> es(B);
  REQUIRE(es.info() == Eigen::Success);
  const double lmin = es.eigenvalues().minCoeff(), lmax = es.eigenvalues().maxCoeff();
  INFO("lambda(B_w,ff) in [" << lmin << ", " << lmax << "]");
  REQUIRE(lmin > 0);  // the leaders pin the formation

  for (int D = 0; D <= 4; ++D) {
    const double limit = hw::SampledGainLimit<double>(D), lm = hw::LevinMayLimit(D);
    INFO("D = " << D);
    std::mt19937_64 rng(3000 + D);
    {
      // Constant dt·k with q = dt·k·λ_max = 0.99 q̄: every mode has q_i = dt·k·λ_i <= 0.99 q̄.
      const double c = 0.99 * limit / lmax;
      const long steps = static_cast<long>(std::ceil(30 / (c * lmin))) + 20000;
      INFO("0.99 * limit, " << steps << " steps");
      CHECK(RunMatrix(B, D, steps, rng, [&](long) { return c; }) < 1e-6);
    }
    {
      // Time-varying gain k(t_k): dt·k_k·λ_max uniform in [0.1, 0.99] q̄.
      std::uniform_real_distribution<double> U(0.1, 0.99);
      const long steps = static_cast<long>(std::ceil(30 / (0.1 * limit / lmax * lmin))) + 20000;
      std::vector<double> c(steps);
      for (double& x : c) x = U(rng) * limit / lmax;
      INFO("time-varying, " << steps << " steps");
      CHECK(RunMatrix(B, D, steps, rng, [&](long k) { return c[k]; }) < 1e-6);
    }
    {
      // Just inside the exact constant-gain limit: decays; just outside: diverges.
      const double cin = 0.99 * lm / lmax, cout = 1.01 * lm / lmax;
      const long steps = static_cast<long>(std::ceil(30 / (cin * lmin))) + 60000;
      INFO("0.99 / 1.01 * Levin-May, " << steps << " steps");
      CHECK(RunMatrix(B, D, steps, rng, [&](long) { return cin; }) < 1e-6);
      CHECK(RunMatrix(B, D, 60000, rng, [&](long) { return cout; }) > 1e6);
    }
  }
}

TEST_CASE("noise feedback: ||P_ghat g*|| <= eta, and sin(eta) is the worst single term", "[hardware]") {
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> Ang(-M_PI, M_PI), Eta(0, 1.5), Unit(-1, 1);
  std::uniform_int_distribution<int> Deg(1, 8);
  auto proj = [](const Eigen::Vector2d& g) -> Eigen::Matrix2d {
    return Eigen::Matrix2d::Identity() - g * g.transpose() / g.squaredNorm();
  };
  auto unit = [](double a) { return Eigen::Vector2d(std::cos(a), std::sin(a)); };
  for (int trial = 0; trial < 2000; ++trial) {
    const double eta = Eta(rng);
    const int deg = Deg(rng);
    INFO("eta = " << eta << ", degree " << deg);
    Eigen::Vector2d sum = Eigen::Vector2d::Zero();
    for (int j = 0; j < deg; ++j) {
      const double a = Ang(rng), err = eta * Unit(rng);
      const Eigen::Vector2d g_star = unit(a), g_hat = unit(a + err);
      // At the target g = g*, so P_g g* = 0 and the term is P_ĝ g*.
      CHECK((proj(g_star) * g_star).norm() <= 1e-15);
      const double term = (proj(g_hat) * g_star).norm();
      CHECK(term == Approx(std::abs(std::sin(err))).margin(1e-15));
      CHECK(term <= eta + 1e-15);
      sum += proj(g_hat) * g_star;
    }
    CHECK(sum.norm() <= hw::NoiseFeedbackBound<double>(deg, eta) + 1e-14);
    // The worst single term: one bearing off by exactly η.
    const double a = Ang(rng);
    const double worst = (proj(unit(a + eta)) * unit(a)).norm();
    CHECK(worst == Approx(std::sin(eta)).margin(1e-15));
    CHECK(worst >= hw::NoiseFeedbackWorstLower<double>(eta) - 1e-15);
    CHECK(hw::NoiseFeedbackWorstLower<double>(eta) <= hw::NoiseFeedbackBound<double>(1, eta));
  }
  // Away from the target (g ≠ g*) each term of NoiseFeedbackBound is
  // ‖(P_ĝ − P_g) g*‖ <= ‖P_ĝ − P_g‖₂ = sin∠(ĝ, g) <= η.
  for (int trial = 0; trial < 2000; ++trial) {
    const double eta = Eta(rng), a = Ang(rng), err = eta * Unit(rng);
    const Eigen::Vector2d g = unit(a), g_hat = unit(a + err), g_star = unit(Ang(rng));
    INFO("eta = " << eta << ", error " << err);
    const Eigen::Matrix2d diff = proj(g_hat) - proj(g);
    CHECK(diff.norm() / std::sqrt(2.0) ==
          Approx(std::abs(std::sin(err))).margin(1e-15));  // rank 2, equal singular values
    CHECK((diff * g_star).norm() <= hw::NoiseFeedbackBound<double>(1, eta) + 1e-15);
  }
  // η − η³/6 by hand: η = 0.3 gives 0.3 − 0.027/6 = 0.2955.
  CHECK(hw::NoiseFeedbackWorstLower<double>(0.3) == Approx(0.2955).epsilon(1e-15));
  CHECK(hw::NoiseFeedbackBound<double>(3, 0.02) == Approx(0.06).epsilon(1e-15));
}

TEST_CASE("FinalErrorBound is delta0 (1 - T/T_bar)^(h beta) e^(-alpha T)", "[hardware]") {
  struct Case {
    double delta0, alpha, beta, h, T, T_bar, want;
  };
  const std::vector<Case> cases{
      // (1 − 1/2)^1 · e^0 = 1/2.
      {1, 0, 1, 1, 1, 2, 0.5},
      // β = 0: 3 · e^{−ln 2 · 1} = 1.5.
      {3, std::log(2.0), 0, 2, 1, 4, 1.5},
      // (1 − 3/4)^{2·1} = 1/16, times 2: 0.125.
      {2, 0, 1, 2, 3, 4, 0.125},
      // §VI: 0.5 · (0.4/35.4)^{2·0.25} · e^{−0.12·35}.
      {0.5, 0.12, 0.25, 2, 35, 35.4, 0.5 * std::sqrt(0.4 / 35.4) * std::exp(-4.2)},
  };
  for (const Case& c : cases) {
    INFO("delta0 " << c.delta0 << ", alpha " << c.alpha << ", beta " << c.beta << ", h " << c.h << ", T " << c.T
                   << ", T_bar " << c.T_bar);
    const double got = hw::FinalErrorBound<double>(c.delta0, c.alpha, c.beta, c.h, c.T, c.T_bar);
    const double formula = c.delta0 * std::pow(1 - c.T / c.T_bar, c.h * c.beta) * std::exp(-c.alpha * c.T);
    CHECK(got == Approx(c.want).epsilon(1e-13));
    CHECK(got == Approx(formula).epsilon(1e-13));
  }
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> U(0.01, 3);
  for (int trial = 0; trial < 500; ++trial) {
    const double delta0 = U(rng), alpha = U(rng), beta = U(rng), h = U(rng), T = U(rng), T_bar = T + U(rng);
    const double formula = delta0 * std::pow(1 - T / T_bar, h * beta) * std::exp(-alpha * T);
    CHECK(hw::FinalErrorBound<double>(delta0, alpha, beta, h, T, T_bar) == Approx(formula).epsilon(1e-12));
  }
}

TEST_CASE("RobotProfile::delay_samples rounds the latency up to whole periods", "[hardware]") {
  RobotProfile p;
  p.control_rate = 80;
  p.latency = 0;
  CHECK(p.delay_samples() == 0);
  p.latency = 0.0125;  // exactly one period at 80 Hz
  CHECK(p.delay_samples() == 1);
  p.latency = 0.013;  // 1.04 periods
  CHECK(p.delay_samples() == 2);
  p.latency = 0.025;  // two periods (0.025 · 80 is not exactly 2 in binary)
  CHECK(p.delay_samples() == 2);
  p.latency = 0.0375;
  CHECK(p.delay_samples() == 3);
  p.latency = 0.001;  // a fraction of a period still delays the command by one sample
  CHECK(p.delay_samples() == 1);
  p.control_rate = 100;
  p.latency = 0.01;
  CHECK(p.delay_samples() == 1);
  p.latency = 0.03;  // 0.03 · 100 = 3.0000000000000004
  CHECK(p.delay_samples() == 3);
  CHECK(p.sample_period() == 0.01);
}

TEST_CASE("DelaySamples: the whole-period rule is absolute and exact (issue 21, item 6)", "[hardware]") {
  // 500 000.0004 periods is 4e-4 from a whole number: D = 500 001 (a relative
  // tolerance of 1e-9 · 500 000 = 5e-4 took it for 500 000).
  CHECK(DelaySamples(500000.0004, 1.0) == 500001);
  CHECK(DelaySamples(500000.0004 / 80.0, 80.0) == 500001);
  RobotProfile p;
  p.control_rate = 1;
  p.latency = 500000.0004;
  CHECK(p.delay_samples() == 500001);
  // Within the double nearest 1e-9 (inclusive) of a whole number: that number.
  CHECK(DelaySamples(1e-9, 1.0) == 0);
  CHECK(DelaySamples(std::nextafter(1e-9, 1.0), 1.0) == 1);
  CHECK(DelaySamples(7 + 0.5e-9, 1.0) == 7);
  CHECK(DelaySamples(7 - 0.5e-9, 1.0) == 7);
  CHECK(DelaySamples(7 + 2e-9, 1.0) == 8);
  CHECK(DelaySamples(7 - 2e-9, 1.0) == 7);
  CHECK(DelaySamples(999999.0 + 1e-6, 1.0) == 1000000);
  // The product latency · rate is exact: 0.1 · 10 is not 1 in rationals, but within 1e-9 of it.
  CHECK(DelaySamples(0.1, 10.0) == 1);
  CHECK(DelaySamples(0.0125, 80.0) == 1);
  CHECK(DelaySamples(0.0, 1e6) == 0);
  CHECK(DelaySamples(1e-3, 1e6) == 1000);
}
