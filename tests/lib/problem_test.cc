// Tests of lib/problem.h: ResolveProblem names everything a control stage
// misses in one message (issue 13: not one missing gain per run).
#include "lib/problem.h"

#include <string>

#include <catch2/catch.hpp>

#include "lib/errors.h"
#include "lib/formation_io.h"

using bearing_cert::InputError;
using bearing_cert::Needs;
using bearing_cert::Overrides;
using bearing_cert::ResolveProblem;
using Catch::Matchers::Equals;

namespace {

bearing_cert::Source SourceOf(const std::string& json) {
  bearing_cert::Source s;
  s.path = "in.json";
  s.formation = bearing_cert::ParseFormation(json, "in.json");
  return s;
}

const char kTriangle[] = R"("target": [[0, 0], [1, 0], [0, 1]], "edges": [[0, 1], [1, 2], [0, 2]])";

}  // namespace

TEST_CASE("ResolveProblem reports every missing gain, gamma and initial at once", "[lib][problem]") {
  const std::string only = std::string("{") + kTriangle + "}";
  SECTION("a file with only target and edges") {
    CHECK_THROWS_WITH(ResolveProblem(SourceOf(only), Overrides{}, Needs::kControl),
                      Equals("gains.a, gains.b, gains.h, gains.T, gamma and initial are missing: give them in the file "
                             "or with --a --b --h --T --gamma (initial, the start p(t0) as n rows of d numbers, only "
                             "in the file)"));
  }
  SECTION("check needs none of them") { CHECK_NOTHROW(ResolveProblem(SourceOf(only), Overrides{}, Needs::kTarget)); }
  SECTION("what the command line gives is not missing") {
    Overrides o;
    o.gains.a = 1;
    o.gains.h = 2;
    CHECK_THROWS_WITH(ResolveProblem(SourceOf(only), o, Needs::kControl),
                      Equals("gains.b, gains.T, gamma and initial are missing: give them in the file or with --b --T "
                             "--gamma (initial, the start p(t0) as n rows of d numbers, only in the file)"));
  }
  SECTION("the gains only") {
    const std::string f = std::string("{") + kTriangle + R"(, "initial": [[0, 0.1], [1, 0], [0, 1]], "gamma": 0.2})";
    CHECK_THROWS_WITH(ResolveProblem(SourceOf(f), Overrides{}, Needs::kControl),
                      Equals("gains.a, gains.b, gains.h and gains.T are missing: give them in the file or with --a --b "
                             "--h --T"));
  }
  SECTION("one thing missing keeps its own message") {
    const std::string no_gamma =
        std::string("{") + kTriangle +
        R"(, "initial": [[0, 0.1], [1, 0], [0, 1]], "gains": {"a": 1, "b": 1, "h": 1, "T": 1}})";
    CHECK_THROWS_WITH(ResolveProblem(SourceOf(no_gamma), Overrides{}, Needs::kControl),
                      Equals("gamma is missing: give the collision radius in the file or with --gamma"));
    const std::string no_b =
        std::string("{") + kTriangle +
        R"(, "initial": [[0, 0.1], [1, 0], [0, 1]], "gains": {"a": 1, "h": 1, "T": 1}, "gamma": 0.1})";
    CHECK_THROWS_WITH(ResolveProblem(SourceOf(no_b), Overrides{}, Needs::kControl),
                      Equals("gains.b is missing: give it in the file's \"gains\" object or with --b"));
    Overrides o;
    o.gains.b = 5;
    const bearing_cert::Problem p = ResolveProblem(SourceOf(no_b), o, Needs::kControl);
    CHECK(p.gains.b == 5);
    CHECK(p.gamma == 0.1);
    CHECK(p.initial.size() == 6);
  }
}
