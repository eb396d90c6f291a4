// Tests of verify/exact_rigidity.h: verdicts against exact rational
// elimination (GMP), witnesses checked exactly, and the traps of issue 3.
#include "verify/exact_rigidity.h"

#include <random>

#include <catch2/catch.hpp>

#include "lib/bearing_laplacian.h"
#include "tests/support/exact.h"
#include "tests/support/fixtures.h"

using namespace bearing_cert;
using bc_test::Edges;
using bc_test::Stack;

namespace {

// The verdict the exact rank demands.
Verdict ExpectedVerdict(const Formation& f) {
  const int dn = f.d * f.n();
  return bc_test::ExactBearingRank(f) == dn - f.d - 1 ? Verdict::kVerified : Verdict::kRefuted;
}

// Checks a certificate against exact elimination, and its witness exactly.
void CheckCertificate(const Formation& f, const RigidityCertificate& c) {
  const int dn = f.d * f.n();
  const int exact_rank = bc_test::ExactBearingRank(f);
  INFO("method: " << c.method << "; reason: " << c.reason << "; exact rank " << exact_rank << " of expected "
                  << dn - f.d - 1);
  CHECK(c.expected_rank == dn - f.d - 1);
  REQUIRE(c.verdict == ExpectedVerdict(f));
  if (c.rank_lower >= 0) CHECK(c.rank_lower <= exact_rank);
  if (c.rank_upper >= 0) CHECK(c.rank_upper >= exact_rank);
  if (c.verdict == Verdict::kVerified) {
    CHECK(c.prime > 0);
    CHECK(c.rank_mod_p == c.expected_rank);
    CHECK(c.rank_lower == c.expected_rank);
    CHECK(c.flex.empty());
  } else {
    REQUIRE(c.flex.size() == static_cast<size_t>(dn));
    CHECK(bc_test::ExactlyInKernel(f, c.flex));
    CHECK(bc_test::OutsideTrivialSpan(f, c.flex));
    CHECK(c.rank_upper <= c.expected_rank - 1);
  }
}

Formation Scaled(Formation f, double s) {
  f.target *= s;
  return f;
}

}  // namespace

TEST_CASE("bundled examples: cube and six robots rigid, box not", "[verify][exact_rigidity]") {
  for (const char* name : {"cube.json", "six_robots.json", "box_not_rigid.json"}) {
    const Formation f = bc_test::Example(name);
    INFO(name);
    CheckCertificate(f, CertifyRigidity(f));
  }
  const RigidityCertificate cube = CertifyRigidity(bc_test::Example("cube.json"));
  CHECK(cube.verdict == Verdict::kVerified);
  CHECK(cube.method == "modular rank");
  const RigidityCertificate box = CertifyRigidity(bc_test::Example("box_not_rigid.json"));
  CHECK(box.verdict == Verdict::kRefuted);
  CHECK(box.method == "exact rational flex");
}

TEST_CASE("two agents are always bearing rigid", "[verify][exact_rigidity]") {
  const Formation f = bc_test::MakeFormation(3, Stack({{0, 0, 0}, {0.1, 0.2, 0.3}}), Edges({{0, 1}}));
  const RigidityCertificate c = CertifyRigidity(f);
  CHECK(c.verdict == Verdict::kVerified);
  CheckCertificate(f, c);
}

TEST_CASE("trap: exactly collinear agents are refuted, never verified", "[verify][exact_rigidity][trap]") {
  SECTION("2D, integer coordinates on y = 2x + 1, complete graph") {
    const Formation f = bc_test::MakeFormation(2, Stack({{0, 1}, {1, 3}, {3, 7}, {-2, -3}}), bc_test::CompleteGraph(4));
    const RigidityCertificate c = CertifyRigidity(f);
    CHECK(c.verdict == Verdict::kRefuted);
    CheckCertificate(f, c);
  }
  SECTION("3D, three agents on a line") {
    const Formation f =
        bc_test::MakeFormation(3, Stack({{1, 2, 3}, {2, 4, 6}, {5, 10, 15}}), bc_test::CompleteGraph(3));
    const RigidityCertificate c = CertifyRigidity(f);
    CHECK(c.verdict == Verdict::kRefuted);
    CheckCertificate(f, c);
  }
  SECTION("collinear at scale 1e-6 (not a power of two) stays exactly collinear on the diagonal") {
    const Formation f =
        Scaled(bc_test::MakeFormation(2, Stack({{1, 1}, {3, 3}, {7, 7}, {-4, -4}}), bc_test::CompleteGraph(4)), 1e-6);
    REQUIRE(bc_test::ExactBearingRank(f) < 5);
    CheckCertificate(f, CertifyRigidity(f));
  }
}

TEST_CASE("trap: a triangle of height 1e-7 is rigid", "[verify][exact_rigidity][trap]") {
  const Formation f = bc_test::MakeFormation(2, Stack({{0, 0}, {1, 0}, {0.5, 1e-7}}), bc_test::CompleteGraph(3));
  // The trap: a floating-point rank with tolerance 1e-9 calls it non-rigid.
  const MatX B = BearingLaplacianDense<double>(2, f.target, f.edges);
  Eigen::SelfAdjointEigenSolver<MatX> es(B);
  const int float_rank = static_cast<int>((es.eigenvalues().array() > 1e-9).count());
  CHECK(float_rank == 2);  // wrong: the exact rank is 3
  CHECK(es.eigenvalues()(3) < 1e-13);
  CHECK(bc_test::ExactBearingRank(f) == 3);
  const RigidityCertificate c = CertifyRigidity(f);
  CHECK(c.verdict == Verdict::kVerified);
  CheckCertificate(f, c);
  SECTION("and so is a height of 1e-12 at scale 1e6") {
    const Formation g = bc_test::MakeFormation(2, Stack({{0, 0}, {1e6, 0}, {5e5, 1e-6}}), bc_test::CompleteGraph(3));
    CHECK(CertifyRigidity(g).verdict == Verdict::kVerified);
  }
}

TEST_CASE("trap: 0.1 and 0.3 are not what they look like in binary", "[verify][exact_rigidity][trap]") {
  // (0,0), (0.1,0.3), (0.3,0.9) are collinear in decimal; for the doubles,
  // 0.1·0.9 ≠ 0.3·0.3, so the triangle is (barely) not degenerate: rigid.
  const Formation decimal_collinear =
      bc_test::MakeFormation(2, Stack({{0, 0}, {0.1, 0.3}, {0.3, 0.9}}), bc_test::CompleteGraph(3));
  CHECK(mpq_class(0.1) * mpq_class(0.9) != mpq_class(0.3) * mpq_class(0.3));
  CHECK(bc_test::ExactBearingRank(decimal_collinear) == 3);
  CHECK(CertifyRigidity(decimal_collinear).verdict == Verdict::kVerified);
  CheckCertificate(decimal_collinear, CertifyRigidity(decimal_collinear));
  // (0.2, 0.6) = 2·(0.1, 0.3) exactly in binary too (doubling is exact):
  // genuinely collinear, refuted.
  const Formation binary_collinear =
      bc_test::MakeFormation(2, Stack({{0, 0}, {0.1, 0.3}, {0.2, 0.6}}), bc_test::CompleteGraph(3));
  CHECK(bc_test::ExactBearingRank(binary_collinear) == 2);
  const RigidityCertificate c = CertifyRigidity(binary_collinear);
  CHECK(c.verdict == Verdict::kRefuted);
  CheckCertificate(binary_collinear, c);
}

TEST_CASE("disconnected graphs and trees are refuted with a flex", "[verify][exact_rigidity]") {
  SECTION("two triangles, no edge between them") {
    const Formation f = bc_test::MakeFormation(2, Stack({{0, 0}, {1, 0}, {0, 1}, {5, 5}, {6, 5}, {5, 7}}),
                                               Edges({{0, 1}, {1, 2}, {2, 0}, {3, 4}, {4, 5}, {5, 3}}));
    const RigidityCertificate c = CertifyRigidity(f);
    CHECK(c.verdict == Verdict::kRefuted);
    CHECK_THAT(c.reason, Catch::Matchers::Contains("disconnected"));
    CheckCertificate(f, c);
  }
  SECTION("no edges at all") {
    const Formation f = bc_test::MakeFormation(2, Stack({{0, 0}, {1, 0}}), {});
    CheckCertificate(f, CertifyRigidity(f));
  }
  SECTION("a path in 3D") {
    const Formation f = bc_test::MakeFormation(3, Stack({{0, 0, 0}, {1, 0, 0}, {1, 2, 0}, {1, 2, 3}, {4, 4, 4}}),
                                               Edges({{0, 1}, {1, 2}, {2, 3}, {3, 4}}));
    CheckCertificate(f, CertifyRigidity(f));
  }
  SECTION("a star in 2D") {
    const Formation f =
        bc_test::MakeFormation(2, Stack({{0, 0}, {3, 1}, {-1, 4}, {-2, -5}}), Edges({{0, 1}, {0, 2}, {0, 3}}));
    CheckCertificate(f, CertifyRigidity(f));
  }
}

TEST_CASE("verdicts are scale invariant at 1e6 and 1e-6", "[verify][exact_rigidity][scale]") {
  for (const char* name : {"cube.json", "box_not_rigid.json", "six_robots.json"}) {
    const Formation f = bc_test::Example(name);
    const Verdict base = CertifyRigidity(f).verdict;
    for (double s : {1e6, 1e-6}) {
      INFO(name << " scaled by " << s);
      const Formation g = Scaled(f, s);
      const RigidityCertificate c = CertifyRigidity(g);
      CheckCertificate(g, c);
      // ±1e-6 and ±1e6 keep the cube a cube exactly, so the verdict is unchanged.
      CHECK(c.verdict == base);
    }
  }
}

TEST_CASE("RankModPrime is a lower bound on the exact rank", "[verify][exact_rigidity]") {
  const std::uint32_t primes[] = {1048573u, 1048571u, 65521u, 101u};
  for (const char* name : {"cube.json", "box_not_rigid.json", "six_robots.json"}) {
    const Formation f = bc_test::Example(name);
    const int exact = bc_test::ExactBearingRank(f);
    for (std::uint32_t p : primes) {
      INFO(name << " mod " << p);
      CHECK(RankModPrime(f, p) <= exact);
    }
    CHECK(RankModPrime(f, primes[0]) == exact);  // a large prime is lucky here
  }
  // A tiny prime can lose rank: the triangle (0,0), (3,0), (0,3) mod 3 is the zero matrix.
  const Formation tri = bc_test::MakeFormation(2, Stack({{0, 0}, {3, 0}, {0, 3}}), bc_test::CompleteGraph(3));
  CHECK(bc_test::ExactBearingRank(tri) == 3);
  CHECK(RankModPrime(tri, 3) == 0);
  CHECK(RankModPrime(tri, 1048573u) == 3);
}

TEST_CASE("size limits give inconclusive, with the limit in the reason", "[verify][exact_rigidity]") {
  RigidityOptions o;
  o.max_dim = 10;
  const RigidityCertificate c = CertifyRigidity(bc_test::Example("cube.json"), o);
  CHECK(c.verdict == Verdict::kInconclusive);
  CHECK_THAT(c.reason, Catch::Matchers::Contains("10"));
  RigidityOptions o2;
  o2.max_flex_dim = 10;
  o2.sparse_flex = false;  // the limit of the whole-matrix CRT search (the sparse search has none)
  const RigidityCertificate b = CertifyRigidity(bc_test::Example("box_not_rigid.json"), o2);
  CHECK(b.verdict == Verdict::kInconclusive);
  CHECK_THAT(b.reason, Catch::Matchers::Contains("10"));
  CHECK(b.rank_lower == 18);  // still a proven lower bound
}

TEST_CASE("generic non-rigid formations with large coordinates are refuted", "[verify][exact_rigidity]") {
  // 2n − 4 edges in the plane: one short of a Laman count, never rigid; large
  // integer coordinates make the flex's rationals large.
  std::mt19937 rng(17);
  std::uniform_int_distribution<int> coord(-1000, 1000);
  for (int trial = 0; trial < 5; ++trial) {
    const int n = 6 + trial;
    VecX p(2 * n);
    for (int i = 0; i < 2 * n; ++i) p[i] = coord(rng);
    std::vector<Edge> edges;
    for (int i = 1; i < n; ++i) edges.push_back({i - 1, i});  // path: n − 1 edges
    for (int i = 0; static_cast<int>(edges.size()) < 2 * n - 4; ++i) edges.push_back({i, i + 2});
    const Formation f = bc_test::MakeFormation(2, p, edges);
    INFO("n = " << n);
    REQUIRE(bc_test::ExactBearingRank(f) < 2 * n - 3);
    CheckCertificate(f, CertifyRigidity(f));
  }
}
