#include "reports/animation.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>
#include <vector>

namespace bearing_cert {
namespace {

struct Point {
  double x = 0, y = 0;
};

// The drawing plane: (x, y) in 2D; otherwise a view of (x, y, z) turned 25°
// about z and tilted 20°, so that no two cube vertices fall on one point.
Point Project(const VecX& p, int i, int d) {
  const double x = p[i * d], y = p[i * d + 1];
  if (d == 2) return {x, y};
  const double z = p[i * d + 2];
  const double a = 25 * M_PI / 180, b = 20 * M_PI / 180;
  const double depth = x * std::sin(a) + y * std::cos(a);
  return {x * std::cos(a) - y * std::sin(a), z * std::cos(b) + depth * std::sin(b)};
}

std::string Num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f", v);
  return buf;
}

}  // namespace

std::string TrajectoryAnimationSvg(const Formation& f, const analysis::SimulationResult& sim, int frames,
                                   double seconds) {
  const int n = f.n(), d = f.d;
  const auto& rows = sim.rows;
  std::vector<const analysis::TrajectoryRow*> picked;
  if (!rows.empty() && frames >= 2) {
    const double t0 = rows.front().t, t1 = rows.back().t;
    size_t k = 0;
    for (int q = 0; q < frames; ++q) {
      const double t = t0 + (t1 - t0) * q / (frames - 1);
      while (k + 1 < rows.size() && rows[k + 1].t <= t) ++k;
      if (rows[k].p.size() == static_cast<Eigen::Index>(n) * d) picked.push_back(&rows[k]);
    }
  }
  // Bounds over the target and every frame.
  double xmin = std::numeric_limits<double>::infinity(), xmax = -xmin, ymin = xmin, ymax = -xmin;
  auto extend = [&](const Point& p) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y)) return;
    xmin = std::min(xmin, p.x);
    xmax = std::max(xmax, p.x);
    ymin = std::min(ymin, p.y);
    ymax = std::max(ymax, p.y);
  };
  for (int i = 0; i < n; ++i) extend(Project(f.target, i, d));
  for (const auto* r : picked)
    for (int i = 0; i < n; ++i) extend(Project(r->p, i, d));
  if (!(xmax > xmin)) xmax = xmin + 1;
  if (!(ymax > ymin)) ymax = ymin + 1;
  const double W = 480, H = 360, pad = 24;
  const double scale = std::min((W - 2 * pad) / (xmax - xmin), (H - 2 * pad) / (ymax - ymin));
  auto X = [&](const Point& p) { return pad + (p.x - xmin) * scale + ((W - 2 * pad) - (xmax - xmin) * scale) / 2; };
  auto Y = [&](const Point& p) { return H - pad - (p.y - ymin) * scale - ((H - 2 * pad) - (ymax - ymin) * scale) / 2; };
  const std::vector<bool> leader = f.leader_mask();

  std::ostringstream o;
  o << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << W << "\" height=\"" << H << "\" viewBox=\"0 0 " << W
    << " " << H << "\" font-family=\"sans-serif\" font-size=\"11\">\n";
  o << "<title>" << (d == 2 ? "" : "oblique view: ") << "agents from p(t0) to the target, " << Num(seconds)
    << " s per loop (simulation, not a certificate)</title>\n";
  o << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  for (const Edge& e : f.edges) {
    const Point a = Project(f.target, e.i, d), b = Project(f.target, e.j, d);
    o << "<line x1=\"" << Num(X(a)) << "\" y1=\"" << Num(Y(a)) << "\" x2=\"" << Num(X(b)) << "\" y2=\"" << Num(Y(b))
      << "\" stroke=\"#d0d0d0\" stroke-width=\"1\"/>\n";
  }
  for (int i = 0; i < n; ++i) {
    const Point t = Project(f.target, i, d);
    o << "<path d=\"M" << Num(X(t) - 4) << " " << Num(Y(t)) << "h8M" << Num(X(t)) << " " << Num(Y(t) - 4)
      << "v8\" stroke=\"#888\" stroke-width=\"1.5\"/>\n";
  }
  if (!picked.empty()) {
    std::string key_times;
    for (size_t q = 0; q < picked.size(); ++q)
      key_times += (q ? ";" : "") + Num(static_cast<double>(q) / std::max<size_t>(1, picked.size() - 1));
    for (int i = 0; i < n; ++i) {
      std::string path, xs, ys;
      for (size_t q = 0; q < picked.size(); ++q) {
        const Point p = Project(picked[q]->p, i, d);
        path += (q ? " L" : "M") + Num(X(p)) + " " + Num(Y(p));
        xs += (q ? ";" : "") + Num(X(p));
        ys += (q ? ";" : "") + Num(Y(p));
      }
      const char* colour = f.leader_follower() && leader[i] ? "#d62728" : "#1f77b4";
      o << "<path d=\"" << path << "\" fill=\"none\" stroke=\"" << colour << "\" stroke-opacity=\"0.35\"/>\n";
      const Point p0 = Project(picked.front()->p, i, d);
      o << "<circle r=\"5\" fill=\"" << colour << "\" cx=\"" << Num(X(p0)) << "\" cy=\"" << Num(Y(p0)) << "\">"
        << "<animate attributeName=\"cx\" dur=\"" << Num(seconds) << "s\" repeatCount=\"indefinite\" keyTimes=\""
        << key_times << "\" values=\"" << xs << "\"/>"
        << "<animate attributeName=\"cy\" dur=\"" << Num(seconds) << "s\" repeatCount=\"indefinite\" keyTimes=\""
        << key_times << "\" values=\"" << ys << "\"/></circle>\n";
    }
  }
  o << "<text x=\"6\" y=\"" << Num(H - 6) << "\" fill=\"#555\">t from " << Num(picked.empty() ? 0 : picked.front()->t)
    << " to " << Num(picked.empty() ? 0 : picked.back()->t) << " s, uniform in t; + targets"
    << (f.leader_follower() ? ", leaders red" : "") << "</text>\n";
  o << "</svg>\n";
  return o.str();
}

}  // namespace bearing_cert
