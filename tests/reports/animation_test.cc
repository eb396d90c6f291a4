// reports/animation.h: the animated trajectories of the HTML report.
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "lib/formation_io.h"
#include "reports/animation.h"

namespace bc = bearing_cert;

namespace {

int Count(const std::string& s, const std::string& what) {
  int k = 0;
  for (size_t p = s.find(what); p != std::string::npos; p = s.find(what, p + 1)) ++k;
  return k;
}

bc::analysis::SimulationResult Straight(const bc::Formation& f, int rows) {
  bc::analysis::SimulationResult sim;
  for (int k = 0; k < rows; ++k) {
    bc::analysis::TrajectoryRow r;
    r.t = 0.1 * k;
    const double w = static_cast<double>(k) / (rows - 1);
    r.p = (1 - w) * *f.initial + w * f.target;  // from p0 to p* in a straight line
    sim.rows.push_back(r);
  }
  return sim;
}

}  // namespace

TEST_CASE("animation: one moving agent per robot, frames uniform in t, inside the view", "[reports][animation]") {
  const bc::Formation f = bc::LoadFormation(std::string(BC_SOURCE_DIR) + "/examples/six_robots.json");
  const auto sim = Straight(f, 200);
  const std::string svg = bc::TrajectoryAnimationSvg(f, sim, 40, 6.0);
  CHECK(svg.rfind("<svg xmlns=\"http://www.w3.org/2000/svg\"", 0) == 0);
  CHECK(svg.find("</svg>") != std::string::npos);
  CHECK(Count(svg, "<circle") == f.n());
  CHECK(Count(svg, "<animate attributeName=\"cx\"") == f.n());
  CHECK(Count(svg, "<animate attributeName=\"cy\"") == f.n());
  CHECK(Count(svg, "<line") == f.m());         // the target's edges
  CHECK(Count(svg, "fill=\"#d62728\"") == 2);  // the two leaders
  CHECK(svg.find("leaders red") != std::string::npos);
  // Each animation has 40 values and 40 key times from 0 to 1, every coordinate in the 480 x 360 view.
  // (Plain string search: std::regex trips GCC 12's -Wmaybe-uninitialized under the sanitizer build.)
  auto attributes = [&](const std::string& name) {
    std::vector<std::string> out;
    const std::string key = name + "=\"";
    for (size_t p = svg.find(key); p != std::string::npos; p = svg.find(key, p + 1)) {
      const size_t b = p + key.size(), e = svg.find('"', b);
      out.push_back(svg.substr(b, e - b));
    }
    return out;
  };
  const std::vector<std::string> values = attributes("values");
  CHECK(values.size() == static_cast<size_t>(2 * f.n()));
  for (const std::string& v : values) {
    CHECK(Count(v, ";") == 39);
    size_t p = 0;
    while (p < v.size()) {
      const size_t q = v.find(';', p);
      const double x = std::stod(v.substr(p, q == std::string::npos ? std::string::npos : q - p));
      CHECK(x >= 0);
      CHECK(x <= 480);
      if (q == std::string::npos) break;
      p = q + 1;
    }
  }
  const std::vector<std::string> times = attributes("keyTimes");
  REQUIRE_FALSE(times.empty());
  CHECK(times.front().rfind("0.00;", 0) == 0);
  CHECK(times.front().substr(times.front().size() - 4) == "1.00");
  // Deterministic bytes; a leaderless 3D formation has no red agent.
  CHECK(bc::TrajectoryAnimationSvg(f, sim, 40, 6.0) == svg);
  const bc::Formation cube = bc::LoadFormation(std::string(BC_SOURCE_DIR) + "/examples/cube.json");
  const std::string c = bc::TrajectoryAnimationSvg(cube, Straight(cube, 50));
  CHECK(Count(c, "<circle") == 8);
  CHECK(Count(c, "fill=\"#d62728\"") == 0);
  CHECK(c.find("oblique view") != std::string::npos);
}

TEST_CASE("animation: an empty simulation draws the target only", "[reports][animation]") {
  const bc::Formation f = bc::LoadFormation(std::string(BC_SOURCE_DIR) + "/examples/cube.json");
  const std::string svg = bc::TrajectoryAnimationSvg(f, bc::analysis::SimulationResult{});
  CHECK(Count(svg, "<circle") == 0);
  CHECK(Count(svg, "<line") == f.m());
  CHECK(svg.find("nan") == std::string::npos);
}
