// Tests of lib/formation.h: leader bookkeeping, gain validation, overrides.
#include "lib/formation.h"

#include <limits>

#include <catch2/catch.hpp>

#include "lib/errors.h"
#include "tests/support/fixtures.h"

using namespace bearing_cert;
using Catch::Matchers::Contains;

TEST_CASE("followers, leader mask and follower coordinates", "[lib][formation]") {
  Formation f = bc_test::MakeFormation(3, VecX::LinSpaced(15, 0, 14), {}, {1, 3});
  CHECK(f.n() == 5);
  CHECK(f.leader_follower());
  CHECK(f.followers() == std::vector<int>{0, 2, 4});
  CHECK(f.leader_mask() == std::vector<bool>{false, true, false, true, false});
  // Agents 0, 2, 4 in R³: coordinates 0..2, 6..8, 12..14.
  CHECK(f.follower_coordinates() == std::vector<int>{0, 1, 2, 6, 7, 8, 12, 13, 14});
  f.leaders.clear();
  CHECK_FALSE(f.leader_follower());
  CHECK(f.followers().size() == 5);
}

TEST_CASE("ValidateGains refuses non-positive, non-finite values and T_bar <= T", "[lib][formation]") {
  GainSpec g;
  g.a = 1;
  g.b = 2;
  g.h = 3;
  g.T = 4;
  CHECK_NOTHROW(ValidateGains(g, 0.5));
  CHECK_NOTHROW(ValidateGains(GainSpec{}, std::nullopt));  // every gain optional
  GainSpec bad = g;
  bad.b = -2;
  CHECK_THROWS_WITH(ValidateGains(bad, std::nullopt), Contains("gains.b") && Contains("-2"));
  bad = g;
  bad.h = std::numeric_limits<double>::infinity();
  CHECK_THROWS_WITH(ValidateGains(bad, std::nullopt), Contains("gains.h") && Contains("finite"));
  bad = g;
  bad.a = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_AS(ValidateGains(bad, std::nullopt), InputError);
  CHECK_THROWS_WITH(ValidateGains(g, 0.0), Contains("gamma"));
  bad = g;
  bad.T_bar = 4;
  CHECK_THROWS_WITH(ValidateGains(bad, std::nullopt), Contains("gains.T_bar") && Contains("greater than gains.T"));
}

TEST_CASE("ApplyOverrides replaces only the given values and re-validates", "[lib][formation]") {
  Formation f = bc_test::MakeFormation(2, bc_test::Stack({{0, 0}, {1, 0}}), bc_test::Edges({{0, 1}}));
  f.gains.a = 1;
  f.gains.b = 2;
  f.gains.h = 3;
  f.gains.T = 4;
  Overrides o;
  o.gains.b = 7;
  o.gamma = 0.125;
  ApplyOverrides(o, &f);
  CHECK(*f.gains.a == 1);
  CHECK(*f.gains.b == 7);
  CHECK(*f.gamma == 0.125);
  Overrides bad;
  bad.gains.T_bar = 3;  // below T = 4
  CHECK_THROWS_WITH(ApplyOverrides(bad, &f), Contains("gains.T_bar"));
  Overrides neg;
  neg.gains.a = -1;
  CHECK_THROWS_AS(ApplyOverrides(neg, &f), InputError);
}

TEST_CASE("ResolveGains, RequireInitial and RequireGamma name what is missing", "[lib][formation]") {
  Formation f = bc_test::MakeFormation(2, bc_test::Stack({{0, 0}, {1, 0}}), bc_test::Edges({{0, 1}}));
  f.gains.a = 1;
  f.gains.b = 2;
  f.gains.h = 3;
  CHECK_THROWS_WITH(ResolveGains(f), Contains("gains.T") && Contains("--T"));
  f.gains.T = 4;
  const Gains g = ResolveGains(f);
  CHECK(g.a == 1);
  CHECK(g.T == 4);
  CHECK(!g.T_bar);
  CHECK_THROWS_WITH(RequireInitial(f), Contains("initial"));
  CHECK_THROWS_WITH(RequireGamma(f), Contains("gamma") && Contains("--gamma"));
  f.gamma = 0.5;
  f.initial = f.target;
  CHECK(RequireGamma(f) == 0.5);
  CHECK(RequireInitial(f) == f.target);
}
