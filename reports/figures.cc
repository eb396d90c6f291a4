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

namespace bearing_cert {
namespace {

using analysis::SimulationResult;
using analysis::TrajectoryRow;

// The 3D view: gnuplot's orthographic `set view ROT_X, ROT_Z`. Not the exact
// isometric view (54.74, 45), which draws opposite cube corners on one point.
constexpr double kRotX = 62, kRotZ = 28;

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

// Axis labels, aspect and view shared by every picture of positions.
std::string PositionSetup(int d) {
  std::string s;
  // In 3D long axis labels collide with the tick labels: the caption states the unit.
  const std::string unit = Dims(d) == 3 ? "" : " (length unit of the file)";
  s += "set xlabel " + GnuplotQuote(AxisName(d, 0) + unit) + "\n";
  s += "set ylabel " + GnuplotQuote(AxisName(d, 1) + unit) + "\n";
  if (Dims(d) == 3) {
    s += "set zlabel " + GnuplotQuote(AxisName(d, 2)) + " rotate parallel\n";
    s += "set view " + Num(kRotX) + ", " + Num(kRotZ) + "\n";
    s += "set view equal xyz\nset xyplane relative 0\nset grid x y z lc rgb '#dddddd'\n";
  } else {
    s += "set size ratio -1\nset grid lc rgb '#dddddd'\n";
  }
  s += "set key outside right top\nset offsets graph 0.06, graph 0.06, graph 0.06, graph 0.06\n";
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
                           " with labels offset char 1.2, 1.0 font ',10' tc rgb '#333333' notitle");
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

FigureSpec FormationFigure(const FigureContext& c) {
  const Formation& f = c.formation;
  Picture pic;
  AddEdges(f, f.target, "formation_edges.dat", "lc rgb '#7f7f7f' lw 1.2", "edge of G", &pic);
  AddAgents(f, f.target, "formation", "pt 7 ps 1.8 lc rgb '#1f77b4'", f.leader_follower() ? "follower" : "agent", true,
            &pic);
  FigureSpec fig = NewFigure("formation", "", "Target formation p* with the graph's edges");
  DrawPicture(pic,
              "set title " +
                  GnuplotQuote("target formation p*: n = " + std::to_string(f.n()) + ", m = " + std::to_string(f.m()) +
                               " edges") +
                  "\n" + PositionSetup(f.d),
              f.d, &fig);
  fig.caption =
      "Target positions p* (agent index as in the file, 0-based) and the " + std::to_string(f.m()) +
      " edges of the graph." +
      (f.leader_follower() ? " Leaders are the red squares, labelled L1, L2, ... in the paper's notation." : "") +
      " View: " + ProjectionNote(f.d) + "." +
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
  DrawPicture(pic, "set title 'initial positions p(t_0)'\n" + PositionSetup(f.d), f.d, &fig);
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
  const std::string header = "set title 'trajectories'\n" + PositionSetup(f.d);
  if (sim.rows.empty()) {
    fig.plot.commands = EmptyPlot("the simulation recorded no rows (" + sim.message + ")", false);
    fig.caption = "No trajectory: the simulation recorded no samples.";
    return fig;
  }
  const VecX& end = sim.rows.back().p;
  const std::vector<int> agents = CurveAgents(f, false);
  const bool legend = agents.size() <= 12;
  Picture pic;
  std::ostringstream traj;
  std::vector<std::string> curves;
  for (std::size_t k = 0; k < agents.size(); ++k) {
    const int i = agents[k];
    for (const TrajectoryRow& row : sim.rows) {
      bool ok = row.p.size() == f.target.size();
      for (int q = 0; ok && q < Dims(f.d); ++q) ok = Finite(row.p[f.d * i + q]);
      if (ok) traj << Coords(row.p, f.d, i) << "\n";
    }
    traj << "\n\n";
    curves.push_back("'gnuplot/trajectories.dat' index " + std::to_string(k) + " using " + XY(f.d) +
                     " with lines lw 2 " + Color(k) + " " +
                     (legend ? "title " + GnuplotQuote("agent " + std::to_string(i)) : std::string("notitle")));
  }
  pic.data.emplace_back("trajectories.dat", traj.str());
  if (!legend) OneTitle(&curves, "trajectories (" + std::to_string(agents.size()) + " agents)");
  pic.clauses = curves;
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
  std::string s =
      "set title 'position error'\nset xlabel 't - t_0 [s]'\nset ylabel '‖p(t) - p*‖ (log scale)'\n"
      "set key top right opaque box\n";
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
  std::string s =
      "set title 'position error against s = ln μ'\nset xlabel 's = ln μ(t) (dimensionless)'\n"
      "set ylabel '‖p - p*‖ (log scale)'\nset key top right opaque box\n";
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

// One data block per agent of ‖u_i‖ against t (all samples with finite
// values) or against s (samples before t0+T with positive values, for a log
// axis), the plot clause of each block (one legend entry above 12 agents),
// and the number of points.
struct AgentCurves {
  std::vector<int> agents;
  std::string data;  ///< also added to the figure's data when there are points
  std::vector<std::string> clauses;
  int points = 0;
};
AgentCurves AgentInputCurves(const Formation& f, const SimulationResult& sim, bool against_s, const std::string& file,
                             FigureSpec* fig) {
  AgentCurves out;
  out.agents = CurveAgents(f, true);
  const bool legend = out.agents.size() <= 12;
  std::ostringstream o;
  for (std::size_t k = 0; k < out.agents.size(); ++k) {
    const int i = out.agents[k];
    for (const TrajectoryRow& row : sim.rows) {
      const double x = against_s ? row.s : row.t;
      if (static_cast<int>(row.u_agent.size()) <= i || !Finite(x)) continue;
      const double u = row.u_agent[i];
      if (against_s ? row.phase == "s" && Positive(u) : Finite(u)) {
        o << Num(x) << " " << Num(u) << "\n";
        ++out.points;
      }
    }
    o << "\n\n";
    out.clauses.push_back(
        "'gnuplot/" + file + "' index " + std::to_string(k) + " using 1:2 with lines lw 2 " + Color(k) + " " +
        (legend ? "title " + GnuplotQuote("‖u_{" + std::to_string(i) + "}‖") : std::string("notitle")));
  }
  if (!legend) OneTitle(&out.clauses, "‖u_i‖ (" + std::to_string(out.agents.size()) + " agents)");
  out.data = o.str();
  if (out.points > 0) fig->plot.data.emplace_back(file, out.data);
  return out;
}

FigureSpec InputFigure(const FigureContext& c) {
  const Formation& f = c.formation;
  const SimulationResult& sim = c.simulation;
  const std::string s =
      "set title 'control inputs'\nset xlabel 't - t_0 [s]'\nset ylabel '‖u_i‖ (length unit / s)'\n"
      "set key outside right top\nset grid lc rgb '#dddddd'\nset yrange [0:*]\n";
  FigureSpec fig = NewFigure("inputs", "Fig. 4(b), 7(c)", "Control input ‖u_i(t)‖ of each agent against time");
  const AgentCurves curves = AgentInputCurves(f, sim, false, "inputs.dat", &fig);
  if (curves.points == 0)
    return EmptyFigure(fig, s, "no finite ‖u_i‖ was recorded", false, "No finite input was recorded.");
  fig.plot.commands = s + MarkT(sim.gains.T) + "plot " + Join(curves.clauses) + "\n";
  const auto peak = sim.PeakInput();
  fig.caption = std::string("‖u_i‖ = ‖ṗ_i‖ at the recorded samples (linear scale)") +
                (f.leader_follower() ? ", followers only (the leaders do not move, u = 0)" : "") + "." +
                (peak ? " Measured peak ‖u‖ = " + Short(*peak) + " at t - t0 = " + Short(sim.peak_input_t) + " s."
                      : " The measured ‖u‖ grows without bound or overflows (non-finite samples are left out).") +
                (sim.peak_input_bound ? " The bound (12)–(14) is " + Short(*sim.peak_input_bound) + "." : "") +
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
      "set title 'control inputs against s = ln μ'\nset xlabel 's = ln μ(t) (dimensionless)'\n"
      "set ylabel '‖u_i‖ (length unit / s, log scale)'\nset key top right opaque box\n";
  const AgentCurves curves = AgentInputCurves(f, sim, true, "inputs_s.dat", &fig);
  if (curves.points == 0)
    return EmptyFigure(fig, s, "no positive finite ‖u_i‖ before t0 + T", true,
                       "No positive finite input was recorded before t0 + T.");
  std::vector<std::string> clauses = curves.clauses;
  s += LogY();
  const double slope = sim.predicted_u_slope;
  if (Finite(slope) && u_last > 0) {
    s += "set samples 1000\npred(s) = " + Num(u_last) + " * exp(" + Num(slope) + " * (s - " + Num(s_last) + "))\n";
    clauses.push_back("pred(x) with lines dt 2 lw 1.5 lc rgb '#d62728' title " +
                      GnuplotQuote("predicted slope 1/h - bλ_w = " + Short(slope) + " (of ‖u‖)"));
  }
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
      SubsetNote(f, curves.agents, true);
  return fig;
}

FigureSpec MinDistanceFigure(const FigureContext& c) {
  const SimulationResult& sim = c.simulation;
  FigureSpec fig =
      NewFigure("min_distance", "Fig. 3(c)", "Minimum inter-agent distance min_{i≠j} ‖p_i − p_j‖ against time, with γ");
  std::string s =
      "set title 'minimum distance between agents'\nset xlabel 't - t_0 [s]'\n"
      "set ylabel 'min_{i≠j} ‖p_i - p_j‖ (length unit of the file)'\nset key bottom right opaque box\n"
      "set offsets 0, 0, graph 0.08, 0\n"
      "set grid lc rgb '#dddddd'\n";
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
  std::string s = "set title " +
                  GnuplotQuote("simulated robots (measurements): the largest " + what + " over " + over +
                               ", worst validation run") +
                  "\nset xlabel 't - t_0 [s]'\nset ylabel " + GnuplotQuote(what + " (m/s)") +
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
  std::vector<std::string> stems = {"formation", "initial", "trajectories", "error_t",
                                    "error_s",   "inputs",  "inputs_s",     "min_distance"};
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
  return {FormationFigure(c), InitialFigure(c), TrajectoryFigure(c), ErrorTimeFigure(c),
          ErrorSFigure(c),    InputFigure(c),   InputTailFigure(c),  MinDistanceFigure(c)};
}

}  // namespace bearing_cert
