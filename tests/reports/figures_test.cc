// Tests of reports/figures.h and reports/gnuplot.h without gnuplot: the
// figures above kMaxColouredAgents agents (bands and the worst agent), the
// certified bound on the inputs, the flex arrows, and the LaTeX commands.
#include "reports/figures.h"

#include <cmath>
#include <string>

#include <catch2/catch.hpp>

#include "reports/gnuplot.h"

using namespace bearing_cert;
using Catch::Matchers::Contains;

namespace {

// n agents on a circle in the plane, a ring of edges, a synthetic simulation
// whose ‖u_i‖ decay like e^{-t}, agent 5's twice as large.
struct Ring {
  Formation f;
  DesignResult design;
  CertifyResult certificate;
  analysis::SimulationResult sim;
  explicit Ring(int n) {
    f.name = "ring";
    f.d = 2;
    f.target = VecX(2 * n);
    for (int i = 0; i < n; ++i) {
      f.target[2 * i] = std::cos(2 * M_PI * i / n);
      f.target[2 * i + 1] = std::sin(2 * M_PI * i / n);
      f.edges.push_back({i, (i + 1) % n});
    }
    f.initial = f.target * 1.1;
    sim.gains.T = 2;
    for (int k = 0; k <= 40; ++k) {
      analysis::TrajectoryRow row;
      row.phase = "s";
      row.t = 0.05 * k;
      row.s = 0.1 * k;
      row.p = f.target * (1 + 0.1 * std::exp(-row.t));
      row.delta_norm = 0.1 * std::exp(-row.t);
      for (int i = 0; i < n; ++i) row.u_agent.push_back((i == 5 ? 2.0 : 1.0) * std::exp(-row.t));
      row.u_norm = std::sqrt(n + 3.0) * std::exp(-row.t);
      row.min_distance = 0.5;
      sim.rows.push_back(row);
    }
    sim.peak_input_t = 0;
    certificate.scalars.peak_input_bound = Interval(40, 41);
    certificate.conclusion = Verdict::kVerified;
  }
  std::vector<FigureSpec> Figures() const {
    return BuildFigures(FigureContext{f, design, certificate, sim, *f.initial});
  }
};

const FigureSpec& Find(const std::vector<FigureSpec>& figures, const std::string& stem) {
  for (const FigureSpec& fig : figures)
    if (fig.plot.stem == stem) return fig;
  FAIL("no figure " << stem);
  return figures.front();
}

}  // namespace

TEST_CASE("Figures: one colour per agent up to 8 agents, then bands and the worst agent", "[reports][figures]") {
  SECTION("8 agents: a legend entry each") {
    const Ring r(8);
    const std::vector<FigureSpec> figs = r.Figures();
    const FigureSpec& in = Find(figs, "inputs");
    CHECK_THAT(in.plot.commands, Contains("‖u_{7}‖"));
    CHECK_THAT(in.plot.commands, !Contains("filledcurves"));
    CHECK_THAT(Find(figs, "trajectories").plot.commands, Contains("\"agent 7\""));
  }
  SECTION("12 agents: the min-max band, the median and agent 5 (the largest peak)") {
    const Ring r(12);
    const std::vector<FigureSpec> figs = r.Figures();
    for (const char* stem : {"inputs", "inputs_s"}) {
      INFO(stem);
      const FigureSpec& in = Find(figs, stem);
      CHECK_THAT(in.plot.commands, Contains("filledcurves"));
      CHECK_THAT(in.plot.commands, Contains("median"));
      CHECK_THAT(in.plot.commands, Contains("‖u_{5}‖ (largest peak)"));
      CHECK_THAT(in.plot.commands, !Contains("‖u_{7}‖"));
      CHECK_THAT(in.caption, Contains("agent 5"));
    }
    const FigureSpec& tr = Find(figs, "trajectories");
    CHECK_THAT(tr.plot.commands, Contains("agent 5 (largest peak"));
    CHECK_THAT(tr.plot.commands, !Contains("\"agent 7\""));
  }
  SECTION("the inputs: log axis, ‖u‖ of the formation, the certified bound, legends outside, no titles") {
    const Ring r(8);
    for (const FigureSpec& fig : r.Figures()) {
      INFO(fig.plot.stem);
      CHECK_THAT(fig.plot.commands, !Contains("set title"));
      CHECK_THAT(fig.plot.commands, Contains("set key outside"));
    }
    const std::vector<FigureSpec> figs = r.Figures();
    const FigureSpec& in = Find(figs, "inputs");
    CHECK_THAT(in.plot.commands, Contains("set logscale y"));
    CHECK_THAT(in.plot.commands, Contains("‖u‖ (all agents)"));
    CHECK_THAT(in.plot.commands, Contains("certified bound ‖u‖ ≤ 41"));
    CHECK_THAT(in.caption, Contains("certified"));
  }
}

TEST_CASE("Figures: a refuted rigidity draws the exact flex as arrows", "[reports][figures]") {
  Ring r(4);
  r.f.target << 1, 0, 0, 1, -1, 0, 0, -1;
  r.certificate.check.rigidity.verdict = Verdict::kRefuted;
  r.certificate.check.rigidity.flex = {"0", "0", "1/2", "0", "0", "0", "-1/2", "0"};
  const std::vector<FigureSpec> figs = r.Figures();
  const FigureSpec& fig = Find(figs, "formation");
  CHECK_THAT(fig.plot.commands, Contains("with vectors"));
  bool found = false;
  for (const auto& [name, content] : fig.plot.data)
    if (name == "formation_flex.dat") {
      found = true;
      // Two agents move (1 and 3), along +x and -x, the longest 30 % of the extent 2.
      CHECK(content == "0 1 0.6 0\n0 -1 -0.6 0\n");
    }
  CHECK(found);
  CHECK_THAT(fig.caption, Contains("2 of 4 agents move"));
}

TEST_CASE("LaTeX commands: labels become LaTeX, file names and colours stay", "[reports][figures]") {
  const std::string in =
      "set xlabel 't - t_0 [s]'\nset ylabel \"‖u_{i}‖ (50% of δ, μ ≤ 2)\"\nset format y '10^{%T}'\n"
      "set label 10 't_0 + T' at 1, graph 0.5 tc rgb '#555555'\n"
      "plot 'gnuplot/a_b.dat' using 1:2 with lines lc rgb '#1f77b4' title 'min–max & λ_w', 3 notitle\n";
  const std::string out = LatexCommands(in);
  CHECK_THAT(out, Contains("set xlabel 't - t$_{0}$ [s]'"));
  CHECK_THAT(out, Contains("set ylabel '$\\| $u$_{i}\\| $ (50\\% of $\\delta $, $\\mu $ $\\le $ 2)'"));
  CHECK_THAT(out, Contains("set format y '$10^{%T}$'"));
  CHECK_THAT(out, Contains("set label 10 't$_{0}$ + T'"));
  CHECK_THAT(out, Contains("'gnuplot/a_b.dat'"));
  CHECK_THAT(out, Contains("'#1f77b4'"));
  CHECK_THAT(out, Contains("title 'min--max \\& $\\lambda _{w}$'"));
  for (char c : out) CHECK(static_cast<unsigned char>(c) < 0x80);
}

TEST_CASE("Print outputs: PDF and LaTeX at both column widths", "[reports][figures]") {
  const std::vector<std::string> files = PrintOutputs("inputs");
  CHECK(files == std::vector<std::string>{"pdf/inputs.pdf", "pdf/inputs_wide.pdf", "latex/inputs.tex",
                                          "latex/inputs.pdf", "latex/inputs_wide.tex", "latex/inputs_wide.pdf"});
  CHECK(GnuplotOptions{}.print);
}
