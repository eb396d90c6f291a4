// Regression cases of issue 9 (soundness), each failing on the code before
// the fix: d*_min missed when non-adjacent agents are closer than 1e-154;
// a start off the target's centroid by 12 ulps silently normalised; claims
// copied from the conclusion; an internal error on all agents at one point;
// and the siblings found on the way.
#include <cctype>
#include <cmath>
#include <cstring>
#include <random>
#include <vector>

#include <catch2/catch.hpp>
#include <gmpxx.h>

#include "lib/design.h"
#include "lib/errors.h"
#include "lib/format.h"
#include "lib/formation_io.h"
#include "lib/geometry.h"
#include "tests/support/certify_check.h"
#include "tests/support/high_precision.h"
#include "verify/certify.h"
#include "verify/min_distance.h"

using namespace bearing_cert;
using bc_test::Big;

namespace {

Formation Parse(const std::string& text) { return ParseFormation(text, "test"); }

CertifyResult Run(const Formation& f, bool normalize = false) {
  CertifyOptions o;
  o.normalize = normalize;
  return Certify(f, ComputeSpectrum(f), o);
}

const CertifiedCondition& Cond(const CertifyResult& r, const std::string& name) {
  for (const auto& c : r.conditions)
    if (c.name == name) return c;
  FAIL("no condition " << name);
  return r.conditions.front();
}

const CertifiedClaim& Claim(const CertifyResult& r, const std::string& name) {
  for (const auto& c : r.claims)
    if (c.name == name) return c;
  FAIL("no claim " << name);
  return r.claims.front();
}

bool Contains(const Interval& iv, const Big& x) { return Big(iv.lower()) <= x && x <= Big(iv.upper()); }

// A triangle plus agent 3 at 1e-170·(1, 1), joined to 1 and 2 only: the
// float squared distance of agents 0 and 3 underflows to 0.
const char* kUnderflowPair = R"({"dimension": 2, "target": [[0,0],[1,0],[0,1],[1e-170,1e-170]],
  "edges": [[0,1],[1,2],[0,2],[1,3],[2,3]], "initial": [[0,0],[1,0],[0,1],[1e-170,1e-170]],
  "gains": {"a": 1, "b": 1e300, "h": 2, "T": 1}, "gamma": 0.1})";

}  // namespace

TEST_CASE("d*_min is enclosed when non-adjacent agents are closer than 1e-154", "[verify][soundness][min_distance]") {
  const Formation f = Parse(kUnderflowPair);
  const Big exact = sqrt(Big(2)) * Big(1e-170);
  const Interval dmin = EncloseMinDistance(f.d, f.target);
  CHECK(std::isfinite(dmin.upper()));
  CHECK(Contains(dmin, exact));
  CHECK(MinDistance(f.d, f.target).distance == Approx(1.4142135623730951e-170));
  const CertifyResult r = Run(f);
  CHECK(Contains(r.scalars.dmin, exact));
  // γ = 0.1 > d*_min: (7) cannot hold, and with it falls Theorem 2.
  CHECK(Cond(r, "collision_7").verdict == Verdict::kRefuted);
  CHECK(r.conclusion != Verdict::kVerified);
  SECTION("every pair at every tiny distance, including subnormal ones") {
    for (double eps : {5e-324, 1e-310, 1e-300, std::ldexp(1.0, -1000), 1e-200, 1e-160, 1e-154, 1e-150}) {
      for (int d : {2, 3, 4}) {
        VecX p = VecX::Zero(3 * d);
        p[d] = 1;        // agent 1 at e_1
        p[2 * d] = eps;  // agent 2 at eps·e_1, next to agent 0 at the origin
        p[2 * d + d - 1] = -eps;
        const Big ex = sqrt(Big(2)) * Big(eps);
        const Interval iv = EncloseMinDistance(d, p);
        INFO("eps = " << eps << ", d = " << d << ", enclosure " << iv.lower() << " " << iv.upper());
        CHECK(Contains(iv, ex));
        CHECK(iv.lower() > 0);
      }
    }
  }
  SECTION("exactly coincident non-adjacent agents give [0, 0]") {
    VecX p(6);
    p << 0, 0, 1, 0, 0, 0;
    CHECK(EncloseMinDistance(2, p).upper() == 0);
  }
}

TEST_CASE("a rigid target with two coincident non-adjacent agents certifies without an internal error",
          "[verify][soundness]") {
  // Agents 0 and 4 at the origin, each joined to 1, 2, 3: d*_min = 0 exactly,
  // so b_min of (9) has a zero divisor (boost::interval threw before).
  const Formation f = Parse(R"({"dimension": 2, "target": [[0,0],[1,0],[0,1],[1,1],[0,0]],
    "edges": [[0,1],[0,2],[0,3],[1,3],[2,3],[4,1],[4,2],[4,3]],
    "initial": [[0,0],[1,0],[0,1],[1,1],[0,0]], "gains": {"a": 1, "b": 5, "h": 2, "T": 1}, "gamma": 0.1})");
  CertifyResult r;
  REQUIRE_NOTHROW(r = Run(f));
  CHECK(r.scalars.dmin.upper() == 0);
  CHECK(Cond(r, "collision_7").verdict == Verdict::kRefuted);
  CHECK(Claim(r, "distance_above_gamma").verdict == Verdict::kRefuted);  // agents 0 and 4 start at distance 0
  CHECK(r.ExitCode() == 1);
}

TEST_CASE("a start 12 ulps off the target's centroid is refuted, not silently normalised", "[verify][soundness]") {
  // The cube scaled to 1e15, every agent shifted by 12 ulps of 1e15 along x.
  Formation f = Parse(R"({"dimension": 3,
    "target": [[-1,-1,-1],[-1,-1,1],[-1,1,-1],[-1,1,1],[1,-1,-1],[1,-1,1],[1,1,-1],[1,1,1]],
    "edges": [[0,1],[0,2],[0,4],[1,3],[1,5],[2,3],[2,6],[3,7],[4,5],[4,6],[5,7],[6,7],[0,7],[1,6],[2,5],[3,4]],
    "initial": [[-1,-1,-1],[-1,-1,1],[-1,1,-1],[-1,1,1],[1,-1,-1],[1,-1,1],[1,1,-1],[1,1,1]],
    "gains": {"a": 0.2, "b": 5, "h": 5, "T": 4}, "gamma": 0.5})");
  f.target *= 1e15;
  VecX p0 = f.target;
  const double ulp = std::nextafter(1e15, 2e15) - 1e15;  // 0.125
  for (int i = 0; i < f.n(); ++i) p0[i * 3] += 12 * ulp;
  f.initial = p0;
  f.gamma = 0.5e15;
  const CertifyResult r = Run(f);
  CHECK_FALSE(r.normalized);
  CHECK(Cond(r, "centroid").verdict == Verdict::kRefuted);
  CHECK(Contains(r.centroid_offset, Big(12) * Big(ulp)));
  CHECK_THAT(r.normalization_note, Catch::Contains("--normalize"));
  CHECK(r.conclusion == Verdict::kRefuted);
  // The centroid is invariant under (2): convergence is refuted by proof.
  CHECK(Claim(r, "convergence_at_t0_plus_T").verdict == Verdict::kRefuted);
  const CertifyResult n = Run(f, true);
  CHECK(n.normalized);
  CHECK(Cond(n, "centroid").verdict == Verdict::kVerified);
  CHECK(Contains(n.normalization_distance, Big(12) * Big(ulp)));
  CHECK_THAT(n.normalization_note, Catch::Contains("p0'"));
  for (const auto& k : n.claims) CHECK((k.verdict != Verdict::kVerified || k.reason.find("p0'") != std::string::npos));
  // The design's estimates are for p0' too: every printed value in its enclosure.
  DesignOptions dopt;
  dopt.normalize = true;
  const DesignResult d = ComputeDesign(f, ComputeSpectrum(f), dopt);
  CHECK(d.scalars.delta0 >= n.scalars.delta0.lower() * (1 - 1e-12));
  CHECK(d.scalars.delta0 <= n.scalars.delta0.upper() * (1 + 1e-12));
}

TEST_CASE("--normalize with every agent of the start at one point is an input error", "[verify][soundness]") {
  // With edges the parser refuses a start where joined agents coincide, so
  // s(t0) = 0 needs a graph without edges.
  const Formation f = Parse(R"({"dimension": 2, "target": [[0,0],[1,0],[0,1]], "edges": [],
    "initial": [[0.25,0.25],[0.25,0.25],[0.25,0.25]], "gains": {"a": 1, "b": 5, "h": 2, "T": 1}, "gamma": 0.1})");
  CertifyOptions o;
  o.normalize = true;
  CHECK_THROWS_AS(ValidateCertifyInput(f, o), InputError);
  CHECK_THROWS_WITH(Certify(f, ComputeSpectrum(f), o), Catch::Contains("one point"));
  // Without --normalize it is a valid question with a refuted answer (scale 0 ≠ s*).
  const CertifyResult r = Run(f);
  CHECK(Cond(r, "scale").verdict == Verdict::kRefuted);
  CHECK(Claim(r, "convergence_at_t0_plus_T").verdict == Verdict::kRefuted);
}

TEST_CASE("each claim has its own verdict; a failed sufficient condition refutes nothing", "[verify][soundness]") {
  // Rigid triangle; the start is the target mirrored in the line y = x
  // (exact in doubles, so centroid and scale are exactly the target's), a
  // small error within (7); but b is far below (9).
  const Formation f = Parse(R"({"dimension": 2, "target": [[0,0.25],[4,3.5],[1.75,2]], "edges": [[0,1],[1,2],[0,2]],
    "initial": [[0.25,0],[3.5,4],[2,1.75]], "gains": {"a": 1, "b": 1e-3, "h": 2, "T": 1}, "gamma": 0.5})");
  const CertifyResult r = Run(f);
  REQUIRE(r.check.rigidity.verdict == Verdict::kVerified);
  REQUIRE(Cond(r, "collision_7").verdict == Verdict::kVerified);
  REQUIRE(Cond(r, "gain_9").verdict == Verdict::kRefuted);
  CHECK(r.conclusion == Verdict::kRefuted);
  // Theorem 1 needs only rigidity and (7).
  CHECK(Claim(r, "distance_above_gamma").verdict == Verdict::kVerified);
  CHECK_THAT(Claim(r, "distance_above_gamma").reason, Catch::Contains("Theorem 1"));
  // (9) failing proves nothing about convergence or the input.
  CHECK(Claim(r, "input_bounded_and_C1").verdict == Verdict::kInconclusive);
  CHECK_THAT(Claim(r, "input_bounded_and_C1").reason, Catch::Contains("gain_9"));
  // The start meets centroid and scale exactly, so convergence is not refuted either.
  CHECK(Cond(r, "centroid").verdict == Verdict::kVerified);
  CHECK(Claim(r, "convergence_at_t0_plus_T").verdict == Verdict::kInconclusive);
}

TEST_CASE("all agents at one point with no edges: a valid file, refuted, no internal error", "[verify][soundness]") {
  const Formation f = Parse(R"({"dimension": 2, "target": [[1,1],[1,1],[1,1]], "edges": [],
    "initial": [[1,1],[1,1],[1,1]], "gains": {"a": 1, "b": 1, "h": 2, "T": 1}, "gamma": 0.1})");
  CheckCertificate c;
  REQUIRE_NOTHROW(c = CertifyCheck(f, ComputeSpectrum(f)));
  CHECK(c.rigidity.verdict == Verdict::kRefuted);
  CertifyResult r;
  REQUIRE_NOTHROW(r = Run(f));
  CHECK(r.ExitCode() == 1);
  // The sparse path (CHOLMOD + Lanczos) met a zero operator: Spectra threw
  // "TridiagEigen: eigen decomposition failed" (found by the fuzzer).
  SpectrumOptions sparse;
  sparse.path = SpectrumOptions::Path::kSparse;
  SpectrumResult s;
  REQUIRE_NOTHROW(s = ComputeSpectrum(f, sparse));
  CHECK_NOTHROW(Certify(f, s));
  // p0 = p*: nothing moves. The start is also the "reflection" (r* = 0), which
  // must not be mistaken for an equilibrium other than p*.
  CHECK(Claim(r, "convergence_at_t0_plus_T").verdict == Verdict::kVerified);
  CHECK(Claim(r, "distance_above_gamma").verdict == Verdict::kRefuted);  // distance 0 < γ at t0
}

namespace {
// The exact rational value of a printed decimal ([-]d[.d][e[+-]d]), by hand:
// strtod would round it back to the nearest double and hide a bound that is
// below the value (0.1 reads as the double above 1/10).
mpq_class ExactDecimalValue(const std::string& text) {
  size_t k = 0;
  const bool negative = !text.empty() && text[0] == '-';
  if (negative) ++k;
  std::string digits;
  long exponent = 0;
  for (; k < text.size() && std::isdigit(static_cast<unsigned char>(text[k])); ++k) digits += text[k];
  if (k < text.size() && text[k] == '.')
    for (++k; k < text.size() && std::isdigit(static_cast<unsigned char>(text[k])); ++k, --exponent) digits += text[k];
  if (k < text.size() && (text[k] == 'e' || text[k] == 'E')) exponent += std::stol(text.substr(k + 1));
  mpz_class m(digits, 10), p10;
  mpz_ui_pow_ui(p10.get_mpz_t(), 10, static_cast<unsigned long>(std::labs(exponent)));
  mpq_class q = exponent >= 0 ? mpq_class(m * p10) : mpq_class(m, p10);
  q.canonicalize();
  return negative ? mpq_class(-q) : q;
}
}  // namespace

TEST_CASE("FormatDirected prints bounds that are bounds, exactly", "[verify][soundness][interval]") {
  // 0.1 and 5e-324 were printed as "0.1" and "4.940656458e-324" for upper
  // bounds: both below the double (found by the Python module's tests, which
  // print with outward rounding). The check compares the decimal exactly.
  std::vector<double> xs{1.0 / 3,
                         -1.0 / 3,
                         2.0 / 3,
                         1e-300 / 3,
                         5e-324,
                         -5e-324,
                         1.7976931348623157e308,
                         0.1,
                         -0.1,
                         0.3,
                         123456789.987654321,
                         4.940656458412465e-324 * 3,
                         2.2250738585072014e-308,
                         9.9999999995e9,
                         999999999.95,
                         1e-5,
                         0.00012345678915};
  std::mt19937_64 rng(20261217);
  std::uniform_int_distribution<std::uint64_t> bits;
  for (int i = 0; i < 20000; ++i) {
    double x;
    const std::uint64_t b = bits(rng);
    std::memcpy(&x, &b, sizeof x);
    if (std::isfinite(x)) xs.push_back(x);
  }
  for (double x : xs) {
    INFO(std::to_string(x) << " = " << FormatNumber(x, 17));
    const std::string lo = FormatDirected(x, false), hi = FormatDirected(x, true);
    INFO(lo << " .. " << hi);
    CHECK(ExactDecimalValue(lo) <= mpq_class(x));
    CHECK(ExactDecimalValue(hi) >= mpq_class(x));
    CHECK(lo.size() <= 24);  // 10 significant digits, not the exact expansion
    CHECK(hi.size() <= 24);
  }
}

TEST_CASE("Schedule (23) with a start 1e-161 off the target: convergence and C1 refuted, never verified",
          "[verify][soundness]") {
  // Found by the property test (issue 12): ||delta(t0)|| underflows in
  // interval arithmetic, so its enclosure reached 0, the (23) refutation was
  // skipped and every hypothesis being verified gave "p(t) reaches p* at
  // t0 + T" verified, which a finite gain never achieves.
  const Formation f = LoadFormation(std::string(BC_SOURCE_DIR) + "/tests/bad_inputs/hostile/tbar_tiny_delta.json");
  REQUIRE(f.gains.T_bar);
  REQUIRE(*f.initial != f.target);
  for (bool sparse : {false, true}) {
    SpectrumOptions so;
    so.path = sparse ? SpectrumOptions::Path::kSparse : SpectrumOptions::Path::kDense;
    const CertifyResult r = Certify(f, ComputeSpectrum(f, so));
    INFO("sparse " << sparse << ", conclusion " << ToString(r.conclusion));
    CHECK(Claim(r, "convergence_at_t0_plus_T").verdict == Verdict::kRefuted);
    CHECK(Claim(r, "input_bounded_and_C1").verdict == Verdict::kRefuted);
  }
}

TEST_CASE("d*_min by the grid: the same enclosure as every pair, on lattices, clusters, tiny and huge scales",
          "[verify][soundness][min_distance]") {
  // Brute force over all pairs: [least lower end, least upper end]. The grid
  // evaluates every pair closer than its cell, so its upper end is the same
  // double and its lower end lies between the brute force's and d_min's
  // enclosure (the exact minimum, 50 digits, inside both).
  std::mt19937_64 rng(2026);
  auto brute = [](int d, const VecX& p) {
    const int n = static_cast<int>(p.size()) / d;
    double lo = INFINITY, hi = INFINITY;
    Big best = -1;
    for (int i = 0; i < n; ++i)
      for (int j = i + 1; j < n; ++j) {
        const Interval e = EnclosePairDistance(d, &p[i * d], &p[j * d]);
        lo = std::min(lo, e.lower());
        hi = std::min(hi, e.upper());
        Big s = 0;
        for (int c = 0; c < d; ++c)
          s += (Big(p[j * d + c]) - Big(p[i * d + c])) * (Big(p[j * d + c]) - Big(p[i * d + c]));
        if (best < 0 || s < best) best = s;
      }
    return std::tuple<double, double, Big>{lo, hi, sqrt(best)};
  };
  auto check = [&](int d, const VecX& p, const std::string& what) {
    INFO(what << ", d = " << d << ", n = " << p.size() / d);
    const Interval g = EncloseMinDistance(d, p);
    const auto [lo, hi, exact] = brute(d, p);
    CHECK(g.upper() == hi);
    CHECK(g.lower() >= lo);
    CHECK(Contains(g, exact));
  };
  for (int d : {2, 3, 4}) {
    for (double scale : {1.0, 1e-200, 1e200, 0x1p-1060, 3e-7}) {
      // A jittered lattice (ties everywhere), uniform points and a tight cluster inside a wide spread.
      const int k = d == 2 ? 8 : d == 3 ? 4 : 3;
      int n = 1;
      for (int c = 0; c < d; ++c) n *= k;
      VecX lattice(n * d), jitter(n * d), cluster(n * d);
      std::uniform_real_distribution<double> u(-1, 1);
      for (int i = 0; i < n; ++i) {
        int r = i;
        for (int c = 0; c < d; ++c, r /= k) {
          lattice[i * d + c] = scale * (r % k);
          jitter[i * d + c] = scale * ((r % k) + 1e-3 * u(rng));
          cluster[i * d + c] = scale * (i < 5 ? 1e-9 * u(rng) : 10 * u(rng));
        }
      }
      check(d, lattice, "lattice, scale " + std::to_string(scale));
      check(d, jitter, "jittered lattice, scale " + std::to_string(scale));
      check(d, cluster, "cluster, scale " + std::to_string(scale));
    }
  }
  SECTION("coordinates whose cell would underflow or overflow: the sweep, the same answer") {
    VecX p(6);
    p << 5e-324, 0, 1e300, 1, -1e300, 2;  // subnormal next to huge coordinates
    check(2, p, "subnormal and huge");
    VecX q(6);
    q << 0, 0, 1e-300, 0, 1e300, 0;
    check(2, q, "cells beyond 2^62");
  }
}
