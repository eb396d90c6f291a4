#include "reports/figures.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>
#include <utility>

#include "lib/conditions.h"
#include "lib/format.h"
#include "lib/geometry.h"

namespace bearing_cert {
namespace {

using analysis::SimulationResult;
using analysis::TrajectoryRow;

// The 3D view: gnuplot's orthographic `set view ROT_X, ROT_Z`. Not the exact
// isometric view (54.74, 45), which draws opposite cube corners on one point.
constexpr double kRotX = 62, kRotZ = 28;
constexpr double kInf = std::numeric_limits<double>::infinity();

std::string Num(double x) { return FormatNumber(x, 10); }

std::string Short(double x) { return FormatNumber(x, 4); }

// Ten colours that stay distinguishable (matplotlib's tab10), cycled.
std::string Color(std::size_t k) {
  static const char* kColors[] = {"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd",
                                  "#8c564b", "#e377c2", "#7f7f7f", "#bcbd22", "#17becf"};
  return std::string("lc rgb '") + kColors[k % 10] + "'";
}

bool Finite(double x) { return std::isfinite(x); }
bool Positive(double x) { return std::isfinite(x) && x > 0; }

// Number of coordinates drawn: 2 in the plane, 3 otherwise (first three of R^d).
int Dims(int d) { return d >= 3 ? 3 : 2; }

std::string Coords(const VecX& p, int d, int i) {
  std::string s;
  for (int c = 0; c < Dims(d); ++c) s += (c ? " " : "") + Num(p[d * i + c]);
  return s;
}

std::string AxisName(int d, int c) {
  if (d <= 3) return std::string(1, "xyz"[c]);
  return "x_" + std::to_string(c + 1);
}

// The bounding box of the drawn points (first Dims(d) coordinates).
struct Box {
  std::array<double, 3> lo{{kInf, kInf, kInf}}, hi{{-kInf, -kInf, -kInf}};
  void Add(const VecX& p, int d) {
    if (d <= 0 || p.size() % d != 0) return;
    for (Eigen::Index i = 0; i < p.size() / d; ++i)
      for (int c = 0; c < Dims(d); ++c) {
        const double x = p[d * i + c];
        if (!std::isfinite(x)) continue;
        lo[c] = std::min(lo[c], x);
        hi[c] = std::max(hi[c], x);
      }
  }
  bool Valid(int d) const {
    for (int c = 0; c < Dims(d); ++c)
      if (!(lo[c] <= hi[c])) return false;
    return true;
  }
  double Span(int d) const {
    double w = 0;
    for (int c = 0; c < Dims(d); ++c) w = std::max(w, hi[c] - lo[c]);
    return w;
  }
};

// Legend below the plot, clear of the data, its entries side by side.
std::string KeyBelow() { return "set key outside below center horizontal Left reverse samplen 2 spacing 1.1\n"; }

// Axis labels, aspect and view shared by every picture of positions. In 3D the
// ranges are padded by 15 % of the largest extent so the agents' labels stay
// clear of the tick labels on the box's edges (`set offsets` does not apply to splot).
std::string PositionSetup(int d, const Box& box) {
  std::string s;
  // In 3D long axis labels collide with the tick labels: the caption states the unit.
  const std::string unit = Dims(d) == 3 ? "" : " (length unit of the file)";
  s += "set xlabel " + GnuplotQuote(AxisName(d, 0) + unit) + "\n";
  s += "set ylabel " + GnuplotQuote(AxisName(d, 1) + unit) + "\n";
  if (Dims(d) == 3) {
    s += "set zlabel " + GnuplotQuote(AxisName(d, 2)) + " rotate parallel\n";
    s += "set view " + Num(kRotX) + ", " + Num(kRotZ) + "\n";
    s += "set view equal xyz\nset xyplane relative 0\nset grid x y z lc rgb '#dddddd'\n";
    if (box.Valid(d)) {
      const double pad = std::max(0.15 * box.Span(d), 1e-9 * (1 + std::abs(box.hi[0])));
      for (int c = 0; c < 3; ++c)
        s += std::string("set ") + "xyz"[c] + "range [" + Num(box.lo[c] - pad) + ":" + Num(box.hi[c] + pad) + "]\n";
    }
  } else {
    s += "set size ratio -1\nset grid lc rgb '#dddddd'\n";
    s += "set offsets graph 0.1, graph 0.1, graph 0.1, graph 0.1\n";
  }
  // Agent labels on an opaque box: legible over the edges behind them.
  s += "set style textbox opaque noborder margins 0.5, 0.5\n";
  // Beside the picture (below it, gnuplot spaces a 3D plot's key wider than the canvas).
  s += "set key outside right top vertical Left reverse samplen 2\n";
  return s;
}

std::string PlotVerb(int d) { return Dims(d) == 3 ? "splot " : "plot "; }
std::string XY(int d) { return Dims(d) == 3 ? "1:2:3" : "1:2"; }
std::string XYL(int d) { return Dims(d) == 3 ? "1:2:3:4" : "1:2:3"; }

// Which agents get a curve: followers with leaders (the leaders do not move),
// everyone otherwise; at most kMaxCurves, evenly spaced.
std::vector<int> CurveAgents(const Formation& f, bool followers_only) {
  std::vector<int> all;
  if (followers_only && f.leader_follower())
    all = f.followers();
  else
    for (int i = 0; i < f.n(); ++i) all.push_back(i);
  if (static_cast<int>(all.size()) <= kMaxCurves) return all;
  std::vector<int> pick;
  for (int k = 0; k < kMaxCurves; ++k)
    pick.push_back(all[static_cast<std::size_t>(k) * (all.size() - 1) / (kMaxCurves - 1)]);
  return pick;
}

// Without a legend per agent, the first curve carries one entry for all of them.
void OneTitle(std::vector<std::string>* curves, const std::string& title) {
  const std::string tail = " notitle";
  if (curves->empty()) return;
  std::string& first = curves->front();
  if (first.size() >= tail.size() && first.compare(first.size() - tail.size(), tail.size(), tail) == 0)
    first = first.substr(0, first.size() - tail.size()) + " title " + GnuplotQuote(title);
}

std::string SubsetNote(const Formation& f, const std::vector<int>& agents, bool followers_only) {
  const int total = followers_only && f.leader_follower() ? static_cast<int>(f.followers().size()) : f.n();
  if (static_cast<int>(agents.size()) >= total) return "";
  return " Only " + std::to_string(agents.size()) + " of the " + std::to_string(total) +
         " agents are drawn (evenly spaced indices), to keep the figure readable.";
}

// "no data" plot: keeps every figure present when the data cannot be drawn.
std::string EmptyPlot(const std::string& why, bool logy) {
  std::string s = "set label 1 " + GnuplotQuote("no data to plot: " + why) + " at graph 0.5, 0.5 center font ',13'\n";
  s += "set xrange [0:1]\n";
  s += logy ? "set logscale y\nset yrange [1e-10:1]\n" : "set yrange [0:1]\n";
  s += "plot NaN notitle\n";
  return s;
}

// Agents (with labels) and edges at positions p: data files and plot clauses.
struct Picture {
  std::vector<std::pair<std::string, std::string>> data;
  std::vector<std::string> clauses;
  int edges_drawn = 0;
};

void AddEdges(const Formation& f, const VecX& p, const std::string& file, const std::string& style,
              const std::string& title, Picture* pic) {
  std::ostringstream o;
  int k = 0;
  for (const Edge& e : f.edges) {
    if (k++ >= kMaxEdges) break;
    o << Coords(p, f.d, e.i) << "\n" << Coords(p, f.d, e.j) << "\n\n";
  }
  pic->edges_drawn = std::min(f.m(), kMaxEdges);
  if (f.m() == 0) return;
  pic->data.emplace_back(file, o.str());
  pic->clauses.push_back("'gnuplot/" + file + "' using " + XY(f.d) + " with lines " + style + " title " +
                         GnuplotQuote(title));
}

void AddAgents(const Formation& f, const VecX& p, const std::string& stem, const std::string& follower_style,
               const std::string& follower_title, bool labels, Picture* pic) {
  const std::vector<bool> leader = f.leader_mask();
  std::ostringstream fo, lo, la;
  int leader_no = 0;
  for (int i = 0; i < f.n(); ++i) {
    std::string label = std::to_string(i);
    if (leader[i]) {
      label += " (L" + std::to_string(++leader_no) + ")";
      lo << Coords(p, f.d, i) << "\n";
    } else {
      fo << Coords(p, f.d, i) << "\n";
    }
    la << Coords(p, f.d, i) << " \"" << label << "\"\n";
  }
  pic->data.emplace_back(stem + "_followers.dat", fo.str());
  pic->clauses.push_back("'gnuplot/" + stem + "_followers.dat' using " + XY(f.d) + " with points " + follower_style +
                         " title " + GnuplotQuote(follower_title));
  if (f.leader_follower()) {
    pic->data.emplace_back(stem + "_leaders.dat", lo.str());
    pic->clauses.push_back("'gnuplot/" + stem + "_leaders.dat' using " + XY(f.d) +
                           " with points pt 5 ps 2.2 lc rgb '#d62728' title 'leader (L1, L2, ...)'");
  }
  if (labels && f.n() <= 100) {
    pic->data.emplace_back(stem + "_labels.dat", la.str());
    pic->clauses.push_back("'gnuplot/" + stem + "_labels.dat' using " + XYL(f.d) +
                           " with labels boxed offset char 1.2, 1.0 font ',10' tc rgb '#333333' notitle");
  }
}

void AddCentroid(const Formation& f, const VecX& p, const std::string& file, Picture* pic) {
  VecX c = VecX::Zero(f.d);
  for (int i = 0; i < f.n(); ++i) c += p.segment(f.d * i, f.d);
  c /= f.n();
  std::string line;
  for (int k = 0; k < Dims(f.d); ++k) line += (k ? " " : "") + Num(c[k]);
  pic->data.emplace_back(file, line + "\n");
  pic->clauses.push_back("'gnuplot/" + file + "' using " + XY(f.d) +
                         " with points pt 1 ps 3 lw 2 lc rgb 'black' title 'centroid'");
}

std::string Join(const std::vector<std::string>& clauses) {
  std::string s;
  for (std::size_t k = 0; k < clauses.size(); ++k) s += (k ? ", \\\n  " : "") + clauses[k];
  return s;
}

// The figure with nothing to draw: the setup, a message in the plot and the caption.
FigureSpec EmptyFigure(FigureSpec fig, const std::string& setup, const std::string& why, bool log_axis,
                       const std::string& caption) {
  fig.plot.commands = setup + EmptyPlot(why, log_axis);
  fig.caption = caption;
  return fig;
}

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// "x y" lines for the rows whose xy(row) is finite in both; returns how many.
template <typename XY>
int XYRows(const std::vector<TrajectoryRow>& rows, std::ostringstream* o, XY xy) {
  int points = 0;
  for (const TrajectoryRow& row : rows) {
    const auto [x, y] = xy(row);
    if (!Finite(x) || !Finite(y)) continue;
    *o << Num(x) << " " << Num(y) << "\n";
    ++points;
  }
  return points;
}

// The picture's data blocks and one plot command after `setup`.
void DrawPicture(const Picture& pic, const std::string& setup, int d, FigureSpec* fig) {
  fig->plot.data = pic.data;
  fig->plot.commands = setup + PlotVerb(d) + Join(pic.clauses) + "\n";
}

// A figure with its file stem, the paper's figure it corresponds to (may be
// empty) and its one-line title.
FigureSpec NewFigure(const std::string& stem, const std::string& paper, const std::string& title) {
  FigureSpec fig;
  fig.plot.stem = stem;
  fig.paper = paper;
  fig.title = title;
  return fig;
}

// An exact rational "p/q" or "p" of the certificate as a double (long double
// in between, so numerators and denominators up to 1e4932 divide correctly).
double RationalToDouble(const std::string& q) {
  const std::size_t slash = q.find('/');
  const long double num = std::strtold(q.substr(0, slash).c_str(), nullptr);
  const long double den = slash == std::string::npos ? 1.0L : std::strtold(q.substr(slash + 1).c_str(), nullptr);
  return static_cast<double>(num / den);
}

// The agent with the largest peak ‖u_i‖ among `agents` (-1 when none is finite).
int WorstAgent(const SimulationResult& sim, const std::vector<int>& agents) {
  int worst = -1;
  double peak = -1;
  for (int i : agents)
    for (const TrajectoryRow& row : sim.rows)
      if (static_cast<int>(row.u_agent.size()) > i && Finite(row.u_agent[i]) && row.u_agent[i] > peak) {
        peak = row.u_agent[i];
        worst = i;
      }
  return worst;
}

FigureSpec FormationFigure(const FigureContext& c) {
  const Formation& f = c.formation;
  Picture pic;
  AddEdges(f, f.target, "formation_edges.dat", "lc rgb '#7f7f7f' lw 1.2", "edge of G", &pic);
  AddAgents(f, f.target, "formation", "pt 7 ps 1.8 lc rgb '#1f77b4'", f.leader_follower() ? "follower" : "agent", true,
            &pic);
  FigureSpec fig = NewFigure("formation", "", "Target formation p* with the graph's edges");
  Box box;
  box.Add(f.target, f.d);
  // A refuted rigidity: the exact flex v as arrows from p*_i, scaled to 30 % of the formation's extent.
  const std::vector<std::string>& flex = c.certificate.check.rigidity.flex;
  std::string flex_note;
  if (c.certificate.check.rigidity.verdict == Verdict::kRefuted &&
      flex.size() == static_cast<std::size_t>(f.target.size())) {
    VecX v(f.target.size());
    for (Eigen::Index q = 0; q < v.size(); ++q) v[q] = RationalToDouble(flex[static_cast<std::size_t>(q)]);
    double longest = 0;
    for (int i = 0; i < f.n(); ++i) longest = std::max(longest, v.segment(f.d * i, Dims(f.d)).norm());
    const double extent = box.Span(f.d);
    if (v.allFinite() && longest > 0 && extent > 0) {
      const double scale = 0.3 * extent / longest;
      std::ostringstream o;
      int drawn = 0;
      for (int i = 0; i < f.n(); ++i) {
        const VecX vi = v.segment(f.d * i, Dims(f.d)) * scale;
        if (vi.norm() <= 1e-9 * extent) continue;  // this agent does not move along v
        o << Coords(f.target, f.d, i);
        for (int k = 0; k < Dims(f.d); ++k) o << " " << Num(vi[k]);
        o << "\n";
        ++drawn;
      }
      VecX tips = f.target;
      for (int i = 0; i < f.n(); ++i) tips.segment(f.d * i, Dims(f.d)) += v.segment(f.d * i, Dims(f.d)) * scale;
      box.Add(tips, f.d);
      pic.data.emplace_back("formation_flex.dat", o.str());
      pic.clauses.push_back("'gnuplot/formation_flex.dat' using " +
                            std::string(Dims(f.d) == 3 ? "1:2:3:4:5:6" : "1:2:3:4") +
                            " with vectors head filled size screen 0.015, 25 lw 2.5 lc rgb '#d62728' title " +
                            GnuplotQuote("exact flex v (B* v = 0), scaled"));
      flex_note =
          " Red arrows: the exact infinitesimal flex v of the certificate (B* v = 0, rational, here rounded "
          "to double), drawn from p*_i and scaled by " +
          Short(scale) + " so the longest is 30 % of the formation's extent (" + std::to_string(drawn) + " of " +
          std::to_string(f.n()) +
          " agents move): moving the agents along v keeps every bearing to first order, so the bearings "
          "do not determine p*" +
          (f.d > 3 ? "; only the flex's first three coordinates are drawn" : "") + ".";
    }
  }
  DrawPicture(pic, PositionSetup(f.d, box), f.d, &fig);
  fig.caption =
      "Target positions p* (agent index as in the file, 0-based) and the " + std::to_string(f.m()) +
      " edges of the graph; n = " + std::to_string(f.n()) + "." +
      (f.leader_follower() ? " Leaders are the red squares, labelled L1, L2, ... in the paper's notation." : "") +
      flex_note + " View: " + ProjectionNote(f.d) + "." +
      (f.m() > kMaxEdges ? " Only the first " + std::to_string(kMaxEdges) + " edges are drawn." : "");
  return fig;
}

FigureSpec InitialFigure(const FigureContext& c) {
  const Formation& f = c.formation;
  FigureSpec fig = NewFigure("initial", "Fig. 3(a)", "Initial positions p(t0)");
  Picture pic;
  AddEdges(f, f.target, "initial_target_edges.dat", "lc rgb '#c7c7c7' dt 3 lw 1", "target p* (edges)", &pic);
  AddEdges(f, c.start, "initial_edges.dat", "lc rgb '#7f7f7f' dt 2 lw 1.2", "bearing p_j - p_i at t0", &pic);
  AddAgents(f, c.start, "initial", "pt 7 ps 1.8 lc rgb '#1f77b4'", "p_i(t0)", true, &pic);
  if (!f.leader_follower()) AddCentroid(f, c.start, "initial_centroid.dat", &pic);
  Box box;
  box.Add(f.target, f.d);
  box.Add(c.start, f.d);
  DrawPicture(pic, PositionSetup(f.d, box), f.d, &fig);
  fig.caption =
      "The start p(t0) the simulation uses, with the graph's edges drawn between the agents (dashed) and "
      "the target p* faintly behind." +
      std::string(f.leader_follower() ? "" : " The plus sign is the centroid p̄(t0).") +
      " View: " + ProjectionNote(f.d) + ".";
  return fig;
}

FigureSpec TrajectoryFigure(const FigureContext& c) {
  const Formation& f = c.formation;
  const SimulationResult& sim = c.simulation;
  FigureSpec fig = NewFigure("trajectories", "Fig. 3(b), 7(a)", "Trajectories p_i(t) with start and end positions");
  Box box;
  box.Add(f.target, f.d);
  box.Add(c.start, f.d);
  for (const TrajectoryRow& row : sim.rows) box.Add(row.p, f.d);
  const std::string header = PositionSetup(f.d, box);
  if (sim.rows.empty()) {
    fig.plot.commands = EmptyPlot("the simulation recorded no rows (" + sim.message + ")", false);
    fig.caption = "No trajectory: the simulation recorded no samples.";
    return fig;
  }
  const VecX& end = sim.rows.back().p;
  const std::vector<int> agents = CurveAgents(f, false);
  // One colour per agent only for a few agents; otherwise grey paths and the worst agent in red.
  const bool coloured = agents.size() <= static_cast<std::size_t>(kMaxColouredAgents);
  const int worst = coloured ? -1 : WorstAgent(sim, agents);
  Picture pic;
  std::ostringstream traj;
  std::vector<std::string> curves;
  auto path = [&](int i, std::ostringstream* o) {
    for (const TrajectoryRow& row : sim.rows) {
      bool ok = row.p.size() == f.target.size();
      for (int q = 0; ok && q < Dims(f.d); ++q) ok = Finite(row.p[f.d * i + q]);
      if (ok) *o << Coords(row.p, f.d, i) << "\n";
    }
    *o << "\n\n";
  };
  for (std::size_t k = 0; k < agents.size(); ++k) {
    const int i = agents[k];
    path(i, &traj);
    curves.push_back("'gnuplot/trajectories.dat' index " + std::to_string(k) + " using " + XY(f.d) +
                     (coloured ? " with lines lw 2 " + Color(k) + " title " + GnuplotQuote("agent " + std::to_string(i))
                               : std::string(" with lines lw 1 lc rgb '#b0b0b0' notitle")));
  }
  pic.data.emplace_back("trajectories.dat", traj.str());
  if (!coloured) OneTitle(&curves, "paths (" + std::to_string(agents.size()) + " agents)");
  pic.clauses = curves;
  if (worst >= 0) {
    std::ostringstream w;
    path(worst, &w);
    pic.data.emplace_back("trajectories_worst.dat", w.str());
    pic.clauses.push_back("'gnuplot/trajectories_worst.dat' using " + XY(f.d) +
                          " with lines lw 2.5 lc rgb '#d62728' title " +
                          GnuplotQuote("agent " + std::to_string(worst) + " (largest peak ‖u_i‖)"));
  }
  AddEdges(f, end, "trajectories_end_edges.dat", "lc rgb '#7f7f7f' dt 2 lw 1", "edges at the end", &pic);
  {
    std::ostringstream so;
    for (int i = 0; i < f.n(); ++i) so << Coords(c.start, f.d, i) << "\n";
    pic.data.emplace_back("trajectories_start.dat", so.str());
    pic.clauses.push_back("'gnuplot/trajectories_start.dat' using " + XY(f.d) +
                          " with points pt 6 ps 1.6 lw 1.5 lc rgb 'black' title 'start p_i(t_0)'");
  }
  AddAgents(f, end, "trajectories_end", "pt 7 ps 1.6 lc rgb '#1f77b4'", "end p_i(t_{end})", false, &pic);
  if (!f.leader_follower()) AddCentroid(f, end, "trajectories_centroid.dat", &pic);
  DrawPicture(pic, header, f.d, &fig);
  fig.caption = "Solid lines: the agents' paths from the start (open circles) to the last sample at t - t0 = " +
                Short(sim.rows.back().t) + " s (filled; t0 + T = " + Short(sim.gains.T) +
                " s), with the edges drawn dashed between the end positions." +
                (coloured ? std::string(" One colour per agent.")
                          : " Grey: every drawn agent's path; red: agent " + std::to_string(worst) +
                                ", the one with the largest peak ‖u_i‖.") +
                (f.leader_follower() ? " Leaders (red squares) do not move."
                                     : " The plus sign is the centroid, which the law keeps fixed.") +
                " View: " + ProjectionNote(f.d) + "." + SubsetNote(f, agents, false);
  return fig;
}

// Vertical dashed line at t0 + T on a time axis.
std::string MarkT(double T) {
  return "set arrow 10 from " + Num(T) + ", graph 0 to " + Num(T) +
         ", graph 1 nohead dt 2 lc rgb '#555555'\nset label 10 't_0 + T' at " + Num(T) +
         ", graph 0.5 center rotate by 90 offset char -1, 0 tc rgb '#555555'\n";
}

std::string LogY() { return "set logscale y\nset format y '10^{%T}'\nset grid lc rgb '#dddddd'\n"; }

FigureSpec ErrorTimeFigure(const FigureContext& c) {
  const SimulationResult& sim = c.simulation;
  const DesignResult& d = c.design;
  FigureSpec fig =
      NewFigure("error_t", "Fig. 4(a), 7(b)", "Position error ‖δ(t)‖ = ‖p(t) − p*‖ against time (log scale)");
  std::ostringstream o;
  const int points = XYRows(sim.rows, &o, [](const TrajectoryRow& row) {
    return std::make_pair(row.t, Positive(row.delta_norm) ? row.delta_norm : kNaN);  // a log axis: ‖δ‖ > 0
  });
  std::string s = "set xlabel 't - t_0 [s]'\nset ylabel '‖p(t) - p*‖ (log scale)'\n" + KeyBelow();
  if (points == 0) return EmptyFigure(fig, s, "no sample with ‖δ‖ > 0", true, "No positive ‖δ‖ was recorded.");
  fig.plot.data.emplace_back("error_t.dat", o.str());
  s += LogY() + MarkT(sim.gains.T);
  std::string plot =
      "plot 'gnuplot/error_t.dat' using 1:2 with linespoints lw 2 pt 7 ps 0.4 lc rgb '#1f77b4' title "
      "'‖δ(t)‖ (simulation)'";
  // The envelope (11) with the design's ᾱ, β̄ at the recorded samples before
  // t0+T (lib/conditions.h Envelope11), as a second data block.
  const bool envelope = Finite(d.alpha) && Finite(d.beta) && d.alpha > 0 && d.beta > 0 && sim.delta0 > 0;
  if (envelope) {
    std::ostringstream env;
    for (const TrajectoryRow& row : sim.rows)
      if (row.phase == "s" && Finite(row.t) && Finite(row.s)) {
        const double e = Envelope11(sim.delta0, d.alpha, d.beta, row.s, row.t);
        if (Positive(e)) env << Num(row.t) << " " << Num(e) << "\n";
      }
    fig.plot.data.emplace_back("error_t_envelope.dat", env.str());
    plot +=
        ", 'gnuplot/error_t_envelope.dat' using 1:2 with lines dt 2 lw 1.5 lc rgb '#d62728' title 'bound (11): "
        "μ^{-β̄} e^{-ᾱ(t-t_0)} ‖δ(t_0)‖'";
  }
  fig.plot.commands = s + plot + "\n";
  fig.caption =
      "‖δ‖ at the recorded samples (uniform in t before t0 + T, then one per decade of ‖δ‖, then after t0 + T"
      " with μ̇ = 0). The dashed vertical line is t0 + T = " +
      Short(sim.gains.T) + " s." +
      (envelope ? " The red dashed curve is the envelope (11) with the design's ᾱ = " + Short(d.alpha) +
                      ", β̄ = " + Short(d.beta) + "; it is a claim of the theorem only when its hypotheses hold."
                : " The envelope (11) is not drawn: the design has no finite positive ᾱ, β̄.");
  return fig;
}

FigureSpec ErrorSFigure(const FigureContext& c) {
  const SimulationResult& sim = c.simulation;
  FigureSpec fig = NewFigure("error_s", "Fig. 4(a), 7(b) against s",
                             "Position error ‖δ‖ against s = ln μ(t) (log scale): the tail exponent");
  std::ostringstream o;
  int points = 0;
  double s_last = 0, d_last = 0;
  for (const TrajectoryRow& row : sim.rows)
    if (row.phase == "s" && Positive(row.delta_norm) && Finite(row.s)) {
      o << Num(row.s) << " " << Num(row.delta_norm) << "\n";
      ++points;
      s_last = row.s;
      d_last = row.delta_norm;
    }
  std::string s = "set xlabel 's = ln μ(t) (dimensionless)'\nset ylabel '‖p - p*‖ (log scale)'\n" + KeyBelow();
  if (points == 0)
    return EmptyFigure(fig, s, "no sample before t0 + T with ‖δ‖ > 0", true,
                       "No positive ‖δ‖ was recorded before t0 + T.");
  fig.plot.data.emplace_back("error_s.dat", o.str());
  s += LogY();
  const std::string measured =
      sim.tail_exponent ? "simulation; fitted tail κ = " + Short(*sim.tail_exponent) : std::string("simulation");
  std::string plot = "plot 'gnuplot/error_s.dat' using 1:2 with linespoints lw 2 pt 7 ps 0.4 lc rgb '#1f77b4' title " +
                     GnuplotQuote("‖δ‖ (" + measured + ")");
  const double k = sim.predicted_tail_exponent;
  const bool predicted = Finite(k) && k > 0 && points > 1;
  if (predicted) {
    s += "set samples 1000\npred(s) = " + Num(d_last) + " * exp(-" + Num(k) + " * (s - " + Num(s_last) + "))\n";
    plot += ", pred(x) with lines dt 2 lw 1.5 lc rgb '#d62728' title " +
            GnuplotQuote("slope of the prediction e^{-bλ_w s}, bλ_w = " + Short(k));
  }
  fig.plot.commands = s + plot + "\n";
  fig.caption =
      "In s = ln μ the finite-time convergence becomes exponential: the tail of ‖δ‖ decays like "
      "μ^{-bλ} = e^{-bλ s} (docs/theory.md §4), a straight line on this axis." +
      (sim.tail_exponent ? " Fitted tail exponent κ = " + Short(*sim.tail_exponent) + " against bλ = " + Short(k) + "."
                         : " The tail was not reached, so no exponent was fitted.") +
      (predicted ? " The red dashed line has the predicted slope, anchored at the last sample." : "");
  return fig;
}

// ‖u_i‖ of the drawn agents against t (every sample) or against s (the
// samples before t0 + T), positive values only (the y-axes are logarithmic):
// one curve per agent for at most kMaxColouredAgents agents, otherwise the
// min–max band over the agents, their median and the worst agent (largest
// peak ‖u_i‖). The data go into the figure under `stem`.
struct AgentCurves {
  std::vector<int> agents;
  std::vector<std::string> clauses;
  int points = 0;
  bool banded = false;
  int worst = -1;            ///< banded only
  double lo = kInf, hi = 0;  ///< range of the values drawn
};
AgentCurves AgentInputCurves(const Formation& f, const SimulationResult& sim, bool against_s, const std::string& stem,
                             FigureSpec* fig) {
  AgentCurves out;
  out.agents = CurveAgents(f, true);
  out.banded = out.agents.size() > static_cast<std::size_t>(kMaxColouredAgents);
  auto x_of = [&](const TrajectoryRow& row) { return against_s ? row.s : row.t; };
  auto use = [&](const TrajectoryRow& row) { return Finite(x_of(row)) && (!against_s || row.phase == "s"); };
  auto value = [&](const TrajectoryRow& row, int i) {
    return static_cast<int>(row.u_agent.size()) > i && Positive(row.u_agent[i]) ? row.u_agent[i] : kNaN;
  };
  auto span = [&](double u) {
    out.lo = std::min(out.lo, u);
    out.hi = std::max(out.hi, u);
  };
  if (!out.banded) {
    std::ostringstream o;
    for (std::size_t k = 0; k < out.agents.size(); ++k) {
      const int i = out.agents[k];
      for (const TrajectoryRow& row : sim.rows) {
        const double u = use(row) ? value(row, i) : kNaN;
        if (!Finite(u)) continue;
        o << Num(x_of(row)) << " " << Num(u) << "\n";
        span(u);
        ++out.points;
      }
      o << "\n\n";
      out.clauses.push_back("'gnuplot/" + stem + ".dat' index " + std::to_string(k) + " using 1:2 with lines lw 1.5 " +
                            Color(k) + " title " + GnuplotQuote("‖u_{" + std::to_string(i) + "}‖"));
    }
    if (out.points > 0) fig->plot.data.emplace_back(stem + ".dat", o.str());
    return out;
  }
  out.worst = WorstAgent(sim, out.agents);
  std::ostringstream band, worst;
  std::vector<double> v;
  for (const TrajectoryRow& row : sim.rows) {
    if (!use(row)) continue;
    v.clear();
    for (int i : out.agents)
      if (Finite(value(row, i))) v.push_back(value(row, i));
    if (v.empty()) continue;
    std::sort(v.begin(), v.end());
    const std::size_t m = v.size() / 2;
    const double median = v.size() % 2 ? v[m] : 0.5 * (v[m - 1] + v[m]);
    band << Num(x_of(row)) << " " << Num(v.front()) << " " << Num(median) << " " << Num(v.back()) << "\n";
    span(v.front());
    span(v.back());
    ++out.points;
    if (out.worst >= 0 && Finite(value(row, out.worst)))
      worst << Num(x_of(row)) << " " << Num(value(row, out.worst)) << "\n";
  }
  if (out.points == 0) return out;
  fig->plot.data.emplace_back(stem + "_band.dat", band.str());
  const std::string n = std::to_string(out.agents.size());
  out.clauses.push_back("'gnuplot/" + stem + "_band.dat' using 1:2:4 with filledcurves fc rgb '#c6dbef' " +
                        "fill solid 1.0 noborder title " + GnuplotQuote("min–max of ‖u_i‖ over " + n + " agents"));
  out.clauses.push_back("'gnuplot/" + stem + "_band.dat' using 1:3 with lines lw 1.5 lc rgb '#1f77b4' title " +
                        GnuplotQuote("median ‖u_i‖"));
  if (out.worst >= 0) {
    fig->plot.data.emplace_back(stem + "_worst.dat", worst.str());
    out.clauses.push_back("'gnuplot/" + stem + "_worst.dat' using 1:2 with lines lw 1.5 lc rgb '#d62728' title " +
                          GnuplotQuote("‖u_{" + std::to_string(out.worst) + "}‖ (largest peak)"));
  }
  return out;
}

// The peak-input bound (12)–(14): the certificate's upper end when it proved
// one, else the design's estimate (not certified); NaN when there is none.
struct PeakBound {
  double value = kNaN;
  bool certified = false;
};
PeakBound PeakInputBound(const FigureContext& c) {
  PeakBound b;
  if (c.certificate.scalars.peak_input_bound && Positive(c.certificate.scalars.peak_input_bound->upper())) {
    b.value = c.certificate.scalars.peak_input_bound->upper();
    b.certified = c.certificate.conclusion == Verdict::kVerified;
  } else if (c.simulation.peak_input_bound && Positive(*c.simulation.peak_input_bound)) {
    b.value = *c.simulation.peak_input_bound;
  }
  return b;
}

std::string BoundClause(const PeakBound& b) {
  return Num(b.value) + " with lines dt 4 lw 2 lc rgb '#2ca02c' title " +
         GnuplotQuote(std::string(b.certified ? "certified" : "uncertified") + " bound ‖u‖ ≤ " + Short(b.value));
}

std::string BoundCaption(const PeakBound& b) {
  if (!Finite(b.value)) return " No peak-input bound (12)–(14) exists for these gains, so none is drawn.";
  return " The green dashed line is the bound (12)–(14) on ‖u‖, " + Short(b.value) +
         (b.certified ? ", certified (the certificate's upper end)"
                      : ", not certified (the theorem's hypotheses are not all verified)") +
         ".";
}

FigureSpec InputFigure(const FigureContext& c) {
  const Formation& f = c.formation;
  const SimulationResult& sim = c.simulation;
  std::string s = "set xlabel 't - t_0 [s]'\nset ylabel '‖u‖, ‖u_i‖ (length unit / s, log scale)'\n" + KeyBelow();
  FigureSpec fig = NewFigure("inputs", "Fig. 4(b), 7(c)", "Control inputs ‖u(t)‖ and ‖u_i(t)‖ against time");
  AgentCurves curves = AgentInputCurves(f, sim, false, "inputs", &fig);
  // ‖u‖ of the whole formation: the quantity the bound (12)–(14) bounds.
  std::ostringstream total;
  double total_hi = 0;
  int total_points = 0;
  std::vector<std::pair<double, double>> total_rows;
  for (const TrajectoryRow& row : sim.rows)
    if (Finite(row.t) && Positive(row.u_norm)) {
      total << Num(row.t) << " " << Num(row.u_norm) << "\n";
      total_rows.emplace_back(row.t, row.u_norm);
      total_hi = std::max(total_hi, row.u_norm);
      ++total_points;
    }
  if (curves.points == 0 && total_points == 0)
    return EmptyFigure(fig, s, "no finite positive ‖u‖ was recorded", true, "No finite input was recorded.");
  std::vector<std::string> clauses;
  if (total_points > 0) {
    fig.plot.data.emplace_back("inputs_total.dat", total.str());
    clauses.push_back("'gnuplot/inputs_total.dat' using 1:2 with lines lw 2.5 lc rgb 'black' title '‖u‖ (all agents)'");
  }
  clauses.insert(clauses.end(), curves.clauses.begin(), curves.clauses.end());
  const PeakBound bound = PeakInputBound(c);
  if (Finite(bound.value)) clauses.push_back(BoundClause(bound));
  const auto peak = sim.PeakInput();
  if (peak && Positive(*peak) && Finite(sim.peak_input_t)) {
    fig.plot.data.emplace_back("inputs_peak.dat", Num(sim.peak_input_t) + " " + Num(*peak) + "\n");
    clauses.push_back("'gnuplot/inputs_peak.dat' using 1:2 with points pt 7 ps 1.2 lc rgb 'black' title " +
                      GnuplotQuote("measured peak " + Short(*peak)));
  }
  // The inputs decay exponentially in t: a log y-axis over ten decades below
  // the largest of the data and the bound, and a t-axis that ends where ‖u‖
  // leaves it (the tail is the next figure, against s).
  double hi = std::max({total_hi, curves.hi, Finite(bound.value) ? bound.value : 0.0, peak ? *peak : 0.0});
  const double lo = std::max(std::min(curves.lo, total_hi > 0 ? total_hi : kInf), hi * 1e-10);
  double t_last = 0;
  for (const auto& [t, u] : total_rows)
    if (u >= lo) t_last = std::max(t_last, t);
  const double t_end = sim.rows.empty() ? 0 : sim.rows.back().t;
  double t_max = t_end;
  if (Finite(t_last) && t_last > 0 && 1.15 * t_last < 0.8 * t_end) t_max = 1.15 * t_last;
  s += LogY() + "set yrange [" + Num(lo) + ":" + Num(3 * hi) + "]\n";
  if (t_max > 0) s += "set xrange [0:" + Num(t_max) + "]\n";
  if (sim.gains.T <= t_max) s += MarkT(sim.gains.T);
  fig.plot.commands = s + "plot " + Join(clauses) + "\n";
  fig.caption =
      std::string("‖u_i‖ = ‖ṗ_i‖ at the recorded samples on a log scale (they decay exponentially in t)") +
      (f.leader_follower() ? ", followers only (the leaders do not move, u = 0)" : "") +
      "; black: ‖u‖ of the whole formation, the quantity the bound (12)–(14) is for." +
      (curves.banded ? " The blue band is the range of ‖u_i‖ over the " + std::to_string(curves.agents.size()) +
                           " drawn agents at each sample, the blue line their median, the red line agent " +
                           std::to_string(curves.worst) + ", the one with the largest peak ‖u_i‖."
                     : std::string(" One colour per agent.")) +
      (peak ? " Measured peak ‖u‖ = " + Short(*peak) + " at t - t0 = " + Short(sim.peak_input_t) + " s (black dot)."
            : " The measured ‖u‖ grows without bound or overflows (non-finite samples are left out).") +
      BoundCaption(bound) +
      (t_max < t_end ? " The t-axis ends at " + Short(t_max) +
                           " s, once ‖u‖ is ten decades below the top of the plot; "
                           "it keeps decaying to t0 + T = " +
                           Short(sim.gains.T) + " s (see the next figure, against s)."
                     : "") +
      SubsetNote(f, curves.agents, true);
  return fig;
}

FigureSpec InputTailFigure(const FigureContext& c) {
  const SimulationResult& sim = c.simulation;
  // The anchor of the predicted slope: the last positive ‖u‖ before t0+T.
  double s_last = 0, u_last = 0;
  for (const TrajectoryRow& row : sim.rows)
    if (row.phase == "s" && Positive(row.u_norm) && Finite(row.s)) {
      s_last = row.s;
      u_last = row.u_norm;
    }
  const Formation& f = c.formation;
  FigureSpec fig = NewFigure("inputs_s", "Fig. 4(b), 7(c) against s",
                             "Control input ‖u_i‖ against s = ln μ(t) (log scale): bounded and smooth in the tail");
  std::string s =
      "set xlabel 's = ln μ(t) (dimensionless)'\nset ylabel '‖u_i‖ (length unit / s, log scale)'\n" + KeyBelow();
  const AgentCurves curves = AgentInputCurves(f, sim, true, "inputs_s", &fig);
  if (curves.points == 0)
    return EmptyFigure(fig, s, "no positive finite ‖u_i‖ before t0 + T", true,
                       "No positive finite input was recorded before t0 + T.");
  std::vector<std::string> clauses = curves.clauses;
  s += LogY();
  const double slope = sim.predicted_u_slope;
  if (Finite(slope) && u_last > 0) {
    s += "set samples 1000\npred(s) = " + Num(u_last) + " * exp(" + Num(slope) + " * (s - " + Num(s_last) + "))\n";
    clauses.push_back("pred(x) with lines dt 2 lw 1.5 lc rgb '#7f7f7f' title " +
                      GnuplotQuote("predicted slope 1/h - bλ_w = " + Short(slope) + " (of ‖u‖)"));
  }
  const PeakBound bound = PeakInputBound(c);
  if (Finite(bound.value)) clauses.push_back(BoundClause(bound));
  fig.plot.commands = s + "plot " + Join(clauses) + "\n";
  fig.caption =
      "In the tail ‖u‖ ~ μ^{1/h − bλ} and ‖du/dt‖ ~ μ^{2/h − bλ} (docs/theory.md §4): u is bounded when the slope "
      "on this axis is negative, C¹ when 2/h − bλ < 0." +
      std::string(sim.tail_u_slope
                      ? " Fitted d ln‖u‖/ds = " + Short(*sim.tail_u_slope) + ", predicted " + Short(slope) + "."
                      : " The tail was not reached, so no slope was fitted.") +
      (sim.tail_du_slope ? " Fitted d ln‖du/dt‖/ds = " + Short(*sim.tail_du_slope) + ", predicted " +
                               Short(sim.predicted_du_slope) + "."
                         : "") +
      (curves.banded ? " The blue band is the range of ‖u_i‖ over the " + std::to_string(curves.agents.size()) +
                           " drawn agents, the blue line their median, the red line agent " +
                           std::to_string(curves.worst) + " (largest peak ‖u_i‖)."
                     : std::string(" One colour per agent.")) +
      (Finite(bound.value) ? BoundCaption(bound) : "") + SubsetNote(f, curves.agents, true);
  return fig;
}

FigureSpec MinDistanceFigure(const FigureContext& c) {
  const SimulationResult& sim = c.simulation;
  FigureSpec fig =
      NewFigure("min_distance", "Fig. 3(c)", "Minimum inter-agent distance min_{i≠j} ‖p_i − p_j‖ against time, with γ");
  std::string s = "set xlabel 't - t_0 [s]'\nset ylabel 'min_{i≠j} ‖p_i - p_j‖ (length unit)'\n" + KeyBelow() +
                  "set offsets 0, 0, graph 0.08, 0\nset grid lc rgb '#dddddd'\n";
  std::ostringstream o;
  const int points =
      XYRows(sim.rows, &o, [](const TrajectoryRow& row) { return std::make_pair(row.t, row.min_distance); });
  if (points == 0) return EmptyFigure(fig, s, "no finite distance was recorded", false, "No distance was recorded.");
  fig.plot.data.emplace_back("min_distance.dat", o.str());
  const double dmin = boost::numeric::median(c.certificate.scalars.dmin);
  s += "set yrange [0:*]\n" + MarkT(sim.gains.T);
  std::string plot =
      "plot 'gnuplot/min_distance.dat' using 1:2 with lines lw 2.5 lc rgb '#1f77b4' title "
      "'min distance (simulation)', " +
      Num(sim.gamma) + " with lines dt 2 lw 2 lc rgb '#d62728' title " +
      GnuplotQuote("γ = " + Short(sim.gamma) + " (collision radius of (7))");
  if (Finite(dmin) && dmin > 0)
    plot += ", " + Num(dmin) + " with lines dt 3 lw 1.5 lc rgb '#7f7f7f' title " +
            GnuplotQuote("d*_{min} = " + Short(dmin) + " (target)");
  fig.plot.commands = s + plot + "\n";
  fig.caption =
      "The smallest distance over all pairs of agents at each recorded sample; the measured minimum over "
      "every accepted step is " +
      Short(sim.min_distance) + " at t - t0 = " + Short(sim.min_distance_t) + " s, against γ = " + Short(sim.gamma) +
      ".";
  return fig;
}

// ---- the trajectory certificate's tube ------------------------------------

// One band of a tube figure: the enclosure [lo, hi] holds over all of [s_lo, s_hi].
struct TubeBand {
  double s_lo, s_hi, lo, hi;
};

// The steps' enclosures of `field` as bands, at most kMaxTubeBands: above it
// each band is the hull of consecutive steps (still an enclosure over their
// union). Steps with a non-finite end are left out (`skipped` counts them).
std::vector<TubeBand> TubeBands(const TrajectoryCertificate& t, Interval TubeSample::*field, int* skipped) {
  const std::size_t n = t.samples.size();
  const std::size_t block = std::max<std::size_t>(1, (n + kMaxTubeBands - 1) / kMaxTubeBands);
  std::vector<TubeBand> bands;
  *skipped = 0;
  for (std::size_t k0 = 0; k0 < n; k0 += block) {
    TubeBand b{kNaN, kNaN, kInf, -kInf};
    for (std::size_t k = k0; k < std::min(n, k0 + block); ++k) {
      const TubeSample& x = t.samples[k];
      const Interval& v = x.*field;
      if (!Finite(x.s_lo) || !Finite(x.s_hi) || !Finite(v.lower()) || !Finite(v.upper())) {
        ++*skipped;
        continue;
      }
      if (!Finite(b.s_lo)) b.s_lo = x.s_lo;
      b.s_hi = x.s_hi;
      b.lo = std::min(b.lo, v.lower());
      b.hi = std::max(b.hi, v.upper());
    }
    if (Finite(b.s_lo)) bands.push_back(b);
  }
  return bands;
}

// "s lo hi" at both ends of each band (gnuplot's filledcurves draws the
// staircase), lo and hi printed outward so the data still enclose. Lower ends
// below `floor` (a log axis: 0) are drawn at it.
std::string BandRows(const std::vector<TubeBand>& bands, double floor) {
  std::ostringstream o;
  for (const TubeBand& b : bands) {
    const std::string lo = b.lo < floor ? Num(floor) : FormatDirected(b.lo, false), hi = FormatDirected(b.hi, true);
    o << Num(b.s_lo) << " " << lo << " " << hi << "\n" << Num(b.s_hi) << " " << lo << " " << hi << "\n";
  }
  return o.str();
}

// The simulation's samples before t0 + T in the tube's s-range, as "s y" lines.
template <typename Y>
int SimulationRows(const SimulationResult& sim, double s_end, std::ostringstream* o, Y y) {
  int points = 0;
  for (const TrajectoryRow& row : sim.rows) {
    if (row.phase != "s" || !Finite(row.s) || row.s > s_end) continue;
    const double v = y(row);
    if (!Finite(v)) continue;
    *o << Num(row.s) << " " << Num(v) << "\n";
    ++points;
  }
  return points;
}

std::string TubeSetup(const std::string& ylabel) {
  return "set xlabel 's = ln μ(t) (dimensionless; the tube is integrated in s)'\nset ylabel " + GnuplotQuote(ylabel) +
         "\n" + KeyBelow() + "set grid lc rgb '#dddddd'\n";
}

// Two panels: the band and the simulation on top (`top`: its setup and plot
// command, drawn without an x label and with its key inside, `key`), and below
// the band's relative width (hi − lo)/hi per step on a log axis, the tube's
// tightness, which the top panel cannot show once the band is thinner than a line.
std::string TubePanels(const std::string& stem, const std::vector<TubeBand>& bands, const std::string& top,
                       const std::string& key, FigureSpec* fig) {
  std::ostringstream w;
  double lo = kInf, hi = 0;
  for (const TubeBand& b : bands) {
    const double rel = b.hi > b.lo && std::abs(b.hi) > 0 ? (b.hi - b.lo) / std::abs(b.hi) : kNaN;
    if (!Positive(rel)) continue;
    lo = std::min(lo, rel);
    hi = std::max(hi, rel);
    w << Num(b.s_lo) << " " << Num(rel) << "\n" << Num(b.s_hi) << " " << Num(rel) << "\n";
  }
  std::string s = "set multiplot\nset lmargin 13\nset rmargin 4\nset origin 0, 0.34\nset size 1, 0.66\n" + top;
  // The top panel: no x label (the bottom one has it), the key inside.
  const std::size_t plot_at = s.rfind("\nplot ");
  s.insert(plot_at + 1, "unset xlabel\nset format x ''\nset key inside " + key + " Left reverse box opaque\n");
  s += "\nset origin 0, 0\nset size 1, 0.36\nunset arrow\nunset label\nunset key\nset offsets 0, 0, 0, 0\n";
  s += "set format x '%g'\nset xlabel 's = ln μ(t) (dimensionless; the tube is integrated in s)'\n";
  s += "set ylabel 'band width (hi - lo)/hi'\n" + LogY();
  if (hi > 0) {
    fig->plot.data.emplace_back(stem + "_width.dat", w.str());
    s += "set yrange [" + Num(lo / 3) + ":" + Num(hi * 3) + "]\nplot 'gnuplot/" + stem +
         "_width.dat' using 1:2 with lines lw 1.5 lc rgb '#e6550d' notitle\n";
  } else {
    s += "set yrange [1e-16:1]\nplot NaN notitle\n";
  }
  return s + "unset multiplot\n";
}

std::string RelativeWidthCaption(const std::vector<TubeBand>& bands) {
  double hi = 0;
  for (const TubeBand& b : bands)
    if (b.hi > b.lo && std::abs(b.hi) > 0) hi = std::max(hi, (b.hi - b.lo) / std::abs(b.hi));
  return " Lower panel: the band's relative width (hi − lo)/hi per step, at most " + Short(hi) +
         " (it holds over the whole step, so it includes the value's change along the step as well as the tube's "
         "uncertainty; the band is thinner than the curve's line where this is small).";
}

// The tube's s-range, 3 % wider on the right so the basin's line at its end shows.
std::string TubeXRange(const std::vector<TubeBand>& bands) {
  const double lo = bands.front().s_lo, hi = bands.back().s_hi;
  return "set xrange [" + Num(lo) + ":" + Num(hi + 0.03 * std::max(hi - lo, 1e-12)) + "]\n";
}

std::string TubeNoData(const FigureContext& c) {
  if (!c.trajectory) return "no trajectory certificate was computed";
  return "the tube recorded no step (" + c.trajectory->stop_reason + ")";
}

// The vertical line where the tube entered the certified basin (schedule (3)).
std::string MarkBasin(const TrajectoryCertificate& t) {
  if (!t.basin.entered || !Finite(t.basin.s)) return "";
  return "set arrow 11 from " + Num(t.basin.s) + ", graph 0 to " + Num(t.basin.s) +
         ", graph 1 nohead dt 2 lc rgb '#2ca02c'\nset label 11 'basin entered' at " + Num(t.basin.s) +
         ", graph 0.5 center rotate by 90 offset char -1, 0 tc rgb '#2ca02c'\n";
}

std::string TubeCaptionTail(const TrajectoryCertificate& t, int skipped, std::size_t bands) {
  std::string s;
  if (bands < t.samples.size() - static_cast<std::size_t>(skipped))
    s += " Each band merges consecutive steps (the hull of their enclosures), " + std::to_string(bands) +
         " bands for " + std::to_string(t.samples.size()) + " steps.";
  if (skipped > 0) s += " " + std::to_string(skipped) + " steps without a finite enclosure are not drawn.";
  if (!t.completed) s += " The tube stopped before it was complete: " + t.stop_reason + ".";
  if (t.basin.entered)
    s += " Green dashed line: where the tube entered the certified basin (s = " + Short(t.basin.s) +
         "); after it ‖δ‖ decays at the proven rate, not drawn here.";
  return s;
}

FigureSpec TubeErrorFigure(const FigureContext& c) {
  FigureSpec fig =
      NewFigure("tube_error", "", "Trajectory certificate: ‖δ‖ as a certified band around the simulation (log scale)");
  const std::string setup = TubeSetup("‖p - p*‖ (log scale)");
  if (!c.trajectory || c.trajectory->samples.empty())
    return EmptyFigure(fig, setup, TubeNoData(c), true, "No band: " + TubeNoData(c) + ".");
  const TrajectoryCertificate& t = *c.trajectory;
  int skipped = 0;
  const std::vector<TubeBand> bands = TubeBands(t, &TubeSample::delta_norm, &skipped);
  // The simulation's ‖δ‖ against the tube's target: p*, or p*' when the tube was retargeted.
  const Formation& f = c.formation;
  const bool same_size = c.start.size() == f.target.size();
  const VecX target = t.retargeted && same_size ? RetargetedTarget<double>(f.d, f.target, c.start) : f.target;
  const double s_end = bands.empty() ? 0 : bands.back().s_hi;
  std::ostringstream sim;
  const int points = SimulationRows(c.simulation, s_end, &sim, [&](const TrajectoryRow& row) {
    const double e = row.p.size() == target.size() ? (row.p - target).norm() : kNaN;
    return Positive(e) ? e : kNaN;
  });
  // The axis floor: a decade below the smallest positive value drawn.
  double smallest = kInf, largest = 0;
  for (const TubeBand& b : bands) {
    if (Positive(b.lo)) smallest = std::min(smallest, b.lo);
    if (Positive(b.hi)) {
      smallest = std::min(smallest, b.hi);
      largest = std::max(largest, b.hi);
    }
  }
  if (!(largest > 0))
    return EmptyFigure(fig, setup, "no step has a positive upper bound of ‖δ‖", true,
                       "No band: no step of the tube has a finite positive upper bound of ‖δ‖.");
  const double floor = smallest / 10;
  fig.plot.data.emplace_back("tube_error_band.dat", BandRows(bands, floor));
  std::string s = setup + LogY() + "set yrange [" + Num(floor) + ":" + Num(3 * largest) + "]\n";
  s += TubeXRange(bands) + MarkBasin(t);
  std::string plot =
      "plot 'gnuplot/tube_error_band.dat' using 1:2:3 with filledcurves fc rgb '#fdd0a2' fill solid 1.0 border lc "
      "rgb '#e6550d' title 'certified enclosure of ‖δ‖ over each step (band)'";
  if (points > 0) {
    fig.plot.data.emplace_back("tube_error_simulation.dat", sim.str());
    plot +=
        ", 'gnuplot/tube_error_simulation.dat' using 1:2 with linespoints lw 1.5 pt 7 ps 0.4 lc rgb '#1f77b4' "
        "title 'simulation (floating-point estimate)'";
  }
  fig.plot.commands = TubePanels("tube_error", bands, s + plot, "right top", &fig);
  bool clamped = false;
  for (const TubeBand& b : bands) clamped = clamped || b.lo < floor;
  fig.caption =
      "Orange band: for every start of the certified set" +
      std::string(t.radius > 0 ? " (the box p0 ± " + Short(t.radius) + ")" : " (the one start p0)") +
      ", ‖δ(s)‖ = ‖p(s) − " + (t.retargeted ? "p*'" : "p*") +
      "‖ lies inside the band over each step of the tube: a certified enclosure, rounded outward. Blue: the "
      "floating-point simulation of the same start, an estimate (" +
      (points > 0 ? std::to_string(points) + " recorded samples" : std::string("no sample in this range")) + ")." +
      (t.retargeted ? " The start misses p*'s centroid or scale, so δ is measured against p*', the target at the "
                      "start's own centroid and scale (same bearings), which the law converges to."
                    : "") +
      (clamped ? " Lower ends at 0 (or below the axis) are drawn at its bottom." : "") + RelativeWidthCaption(bands) +
      TubeCaptionTail(t, skipped, bands.size());
  return fig;
}

FigureSpec TubeMinDistanceFigure(const FigureContext& c) {
  FigureSpec fig = NewFigure("tube_min_distance", "",
                             "Trajectory certificate: the minimum distance as a certified band around the simulation, "
                             "with γ");
  const std::string setup = TubeSetup("min_{i≠j} ‖p_i - p_j‖ (length unit)");
  if (!c.trajectory || c.trajectory->samples.empty())
    return EmptyFigure(fig, setup, TubeNoData(c), false, "No band: " + TubeNoData(c) + ".");
  const TrajectoryCertificate& t = *c.trajectory;
  int skipped = 0;
  const std::vector<TubeBand> bands = TubeBands(t, &TubeSample::min_distance, &skipped);
  if (bands.empty())
    return EmptyFigure(fig, setup, "no step has a finite enclosure", false,
                       "No band: no step of the tube has a finite enclosure of the minimum distance.");
  const double s_end = bands.back().s_hi;
  std::ostringstream sim;
  const int points =
      SimulationRows(c.simulation, s_end, &sim, [](const TrajectoryRow& row) { return row.min_distance; });
  const double gamma = c.simulation.gamma;
  fig.plot.data.emplace_back("tube_min_distance_band.dat", BandRows(bands, -kInf));
  std::string s = setup + "set yrange [0:*]\nset offsets 0, 0, graph 0.08, 0\n";
  s += TubeXRange(bands) + MarkBasin(t);
  std::string plot =
      "plot 'gnuplot/tube_min_distance_band.dat' using 1:2:3 with filledcurves fc rgb '#fdd0a2' fill solid 1.0 "
      "border lc rgb '#e6550d' title 'certified enclosure of the minimum distance over each step (band)'";
  if (points > 0) {
    fig.plot.data.emplace_back("tube_min_distance_simulation.dat", sim.str());
    plot +=
        ", 'gnuplot/tube_min_distance_simulation.dat' using 1:2 with lines lw 2 lc rgb '#1f77b4' title "
        "'simulation (floating-point estimate)'";
  }
  if (Positive(gamma))
    plot += ", " + Num(gamma) + " with lines dt 2 lw 2 lc rgb '#d62728' title " +
            GnuplotQuote("γ = " + Short(gamma) + " (collision radius)");
  fig.plot.commands = TubePanels("tube_min_distance", bands, s + plot, "left center", &fig);
  const TrajectoryClaim* collision = t.Find("collision_avoided");
  fig.caption =
      "Orange band: for every start of the certified set, min_{i≠j} ‖p_i(s) − p_j(s)‖ lies inside the band over each "
      "step of the tube (a certified enclosure, rounded outward). Blue: the floating-point simulation of the same "
      "start, an estimate. Red dashed: γ = " +
      Short(gamma) + "; the collision claim is " + (collision ? ToString(collision->verdict) : "absent") +
      (t.min_distance.certified
           ? ", with the certified minimum over the tube in " + FormatInterval(t.min_distance.range)
           : std::string(", the tube's minimum distance is not certified")) +
      "." + RelativeWidthCaption(bands) + TubeCaptionTail(t, skipped, bands.size());
  return fig;
}

}  // namespace

FigureSpec HardwareSpeedFigure(const RobotProfile& profile, const analysis::HardwareResult& r) {
  const bool wheels = profile.unicycle();
  const std::string what = wheels ? "wheel speed" : "speed";
  const std::string over = wheels ? "the wheels of all robots" : "the robots";
  FigureSpec fig = NewFigure(kHardwareFigureStem, "",
                             "Hardware validation, worst run: the largest commanded and applied " + what +
                                 " against time, with the limit and the certified bound");
  const double limit = profile.speed_limit();
  const HardwareRequirement* peak = r.certificate.Find(wheels ? "peak_wheel_speed" : "peak_speed");
  const double bound = peak ? peak->lhs.upper() : kNaN;
  const bool has_bound = Positive(bound);
  // Legend below the plot, in two columns, clear of the data.
  const int entries = 4 + (has_bound ? 1 : 0);
  std::string s = "set xlabel 't - t_0 [s]'\nset ylabel " + GnuplotQuote(what + " (m/s)") +
                  "\nset grid lc rgb '#dddddd'\nset key outside bottom center horizontal maxrows " +
                  std::to_string((entries + 1) / 2) + " samplen 3 spacing 1.2\n";
  const analysis::ValidationResult* v = r.validation ? &*r.validation : nullptr;
  const std::size_t n = v ? std::min({v->worst_t.size(), v->worst_command.size(), v->worst_applied.size()}) : 0;
  if (n == 0)
    return EmptyFigure(fig, s, v ? "the worst run recorded no samples" : "no validation was run", false,
                       "No validation run was sampled, so there is nothing to draw.");
  // Each point is the largest value over `block` consecutive samples (1 unless there are many).
  const std::size_t block = (n + kMaxHardwarePoints - 1) / kMaxHardwarePoints;
  struct Point {
    double t, command, applied;
  };
  std::vector<Point> points;
  std::size_t peak_at = n;  // the sample of the largest finite command
  for (std::size_t k0 = 0; k0 < n; k0 += block) {
    Point p{kNaN, kNaN, kNaN};
    for (std::size_t k = k0; k < std::min(n, k0 + block); ++k) {
      const double c = v->worst_command[k], a = v->worst_applied[k];
      if (Finite(c) && Finite(v->worst_t[k]) && !(c <= p.command)) {
        p.t = v->worst_t[k];
        p.command = c;
      }
      if (Finite(a) && !(a <= p.applied)) p.applied = a;
      if (Finite(c) && Finite(v->worst_t[k]) && (peak_at == n || c > v->worst_command[peak_at])) peak_at = k;
    }
    if (!Finite(p.t)) p.t = v->worst_t[k0];
    if (Finite(p.t)) points.push_back(p);
  }
  double lo = std::numeric_limits<double>::infinity(), hi = 0;
  auto span = [&](double x) {
    if (Positive(x)) {
      lo = std::min(lo, x);
      hi = std::max(hi, x);
    }
  };
  for (const Point& p : points) {
    span(p.command);
    span(p.applied);
  }
  if (points.empty() || !(hi > 0))
    return EmptyFigure(fig, s, "no finite positive " + what + " was recorded", false,
                       "The worst run recorded no finite positive " + what + ".");
  const double data_lo = lo;
  span(limit);
  if (has_bound) span(bound);
  // A log axis when the values (with the two lines) span more than two decades.
  const bool logy = hi / lo > 100;
  std::ostringstream o;
  auto cell = [&](double y) { return Finite(y) && (!logy || y > 0) ? Num(y) : std::string("NaN"); };
  for (const Point& p : points) o << Num(p.t) << " " << cell(p.command) << " " << cell(p.applied) << "\n";
  fig.plot.data.emplace_back("hardware_speed.dat", o.str());
  const double peak_value = v->worst_command[peak_at], peak_t = v->worst_t[peak_at];
  fig.plot.data.emplace_back("hardware_speed_peak.dat", Num(peak_t) + " " + Num(peak_value) + "\n");
  const double t_end = std::max(points.back().t, profile.T);
  s += "set xrange [" + Num(-0.01 * t_end) + ":" + Num(1.01 * t_end) + "]\n";
  s += logy ? LogY() + "set yrange [" + Num(lo / 2) + ":" + Num(hi * 2) + "]\n"
            : "set yrange [0:" + Num(hi * 1.08) + "]\n";
  // The two lines first, then the applied value (wide, light) over them, the
  // commanded one on top: the two coincide except where saturation acted.
  std::string plot = "plot " + Num(limit) + " with lines lw 2.5 lc rgb '#d62728' title " +
                     GnuplotQuote("limit " + Short(limit) + " m/s (profile)");
  if (has_bound)
    plot += ", " + Num(bound) + " with lines lw 2 dt 4 lc rgb '#2ca02c' title " +
            GnuplotQuote("certified bound " + Short(bound) + " m/s");
  plot += ", 'gnuplot/hardware_speed.dat' using 1:3 with lines lw 3.5 lc rgb '#ffbb78' title " +
          GnuplotQuote("applied (after saturation at the limit)") +
          ", 'gnuplot/hardware_speed.dat' using 1:2 with lines lw 1 lc rgb '#1f77b4' title " +
          GnuplotQuote("commanded (largest over " + std::string(wheels ? "wheels" : "robots") + ")");
  plot += ", 'gnuplot/hardware_speed_peak.dat' using 1:2 with points pt 7 ps 1.5 lc rgb 'black' title " +
          GnuplotQuote("measured peak " + Short(peak_value) + " m/s");
  fig.plot.commands = s + plot + "\n";
  fig.caption =
      "Measurements of simulated robots, not a certificate: validation run " + std::to_string(v->worst_run) + " of " +
      std::to_string(v->runs) + " (run seed " + std::to_string(v->worst_seed) +
      "), the run with the largest commanded " + what + ", replayed at every control sample (" +
      std::to_string(v->samples) + " samples of " + Short(v->sample_period) + " s, " +
      std::to_string(v->delay_samples) + " of delay). Blue: the largest commanded " + what + " over " + over +
      " at each sample, before saturation; light orange underneath: the largest applied one, after it (the two "
      "coincide unless saturation acted). The black dot is the measured peak " +
      Short(peak_value) + " m/s at t − t0 = " + Short(peak_t) + " s. The red line is the profile's " +
      (wheels ? "max_wheel_speed" : "max_speed") + " = " + Short(limit) + " m/s" +
      (has_bound ? "; the green line the certified peak " + Short(bound) + " m/s of the `" + peak->name +
                       "` requirement (" + ToString(peak->verdict) +
                       "), for the continuous-time model plus the bearing-noise term: a run above it falsifies the "
                       "certificate"
                 : "; no certified peak bound is drawn (none was proven)") +
      ". " + std::to_string(v->runs_hitting_limit) + " of " + std::to_string(v->runs) + " runs hit the limit." +
      (logy ? " Logarithmic y-axis: the values span more than two decades (" + Short(data_lo) + " to " + Short(hi) +
                  " m/s)."
            : "") +
      (block > 1 ? " Each point is the largest value over " + std::to_string(block) + " consecutive samples." : "");
  return fig;
}

std::vector<std::string> FigureStems(bool hardware) {
  std::vector<std::string> stems = {"formation", "initial",  "trajectories", "error_t",    "error_s",
                                    "inputs",    "inputs_s", "min_distance", "tube_error", "tube_min_distance"};
  if (hardware) stems.emplace_back(kHardwareFigureStem);
  return stems;
}

std::string ProjectionNote(int d) {
  if (d == 2) return "the x-y plane, equal axis scales";
  std::string which = d == 3 ? "R^3" : "the first three coordinates of R^" + std::to_string(d);
  return "orthographic projection of " + which + " by gnuplot's `set view " + Num(kRotX) + ", " + Num(kRotZ) +
         "` (rotated " + Num(kRotX) + "° about the screen's horizontal axis, then " + Num(kRotZ) +
         "° about the vertical z axis), equal axis scales, coordinates in the file's length unit";
}

std::vector<FigureSpec> BuildFigures(const FigureContext& c) {
  return {FormationFigure(c), InitialFigure(c),   TrajectoryFigure(c),  ErrorTimeFigure(c), ErrorSFigure(c),
          InputFigure(c),     InputTailFigure(c), MinDistanceFigure(c), TubeErrorFigure(c), TubeMinDistanceFigure(c)};
}

}  // namespace bearing_cert
