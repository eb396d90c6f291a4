// The figures of a certification report (the paper's Figs. 3, 4 and 7 and the
// formation itself), each as a gnuplot script over data files.
#pragma once

#include <string>
#include <vector>

#include "analysis/hardware.h"
#include "analysis/simulate.h"
#include "lib/design.h"
#include "lib/formation.h"
#include "lib/robot_profile.h"
#include "reports/gnuplot.h"
#include "verify/certify.h"
#include "verify/trajectory.h"

namespace bearing_cert {

/// What the figures are drawn from. References must outlive the call.
struct FigureContext {
  const Formation& formation;
  const DesignResult& design;
  const CertifyResult& certificate;
  const analysis::SimulationResult& simulation;
  VecX start;  ///< p(t0) the simulation started from
  /// The trajectory certificate of the same start; nullptr: none was computed
  /// (its figures then say so inside the plot).
  const TrajectoryCertificate* trajectory = nullptr;
};

/// One figure of the report: the plot and what to say about it.
struct FigureSpec {
  PlotScript plot;      ///< plot.stem names the files stem.png and stem.svg
  std::string title;    ///< one line
  std::string paper;    ///< the paper's figure it corresponds to, e.g. "Fig. 4(a), 7(b)"; may be empty
  std::string caption;  ///< what is drawn, the view for 3D, what was left out
};

/// Most agents drawn one curve each; above it an evenly spaced subset is drawn.
constexpr int kMaxCurves = 64;
/// Most agents drawn one colour each (with a legend entry each); above it the
/// time plots show the min–median–max band over the agents and the worst agent
/// (largest peak ‖u_i‖), the trajectories grey paths and the worst agent in red.
constexpr int kMaxColouredAgents = 8;
/// Most edges drawn in a formation picture.
constexpr int kMaxEdges = 20000;

/// Most bands drawn per figure of the trajectory certificate's tube; above it
/// consecutive steps are merged (the hull of their enclosures, still one).
constexpr int kMaxTubeBands = 4000;

/// The stems of every figure, in report order; with `hardware`, the hardware
/// section's figure (kHardwareFigureStem) last.
std::vector<std::string> FigureStems(bool hardware = false);

/// The stem of the hardware section's figure.
inline constexpr const char* kHardwareFigureStem = "hardware_speed";
/// Most points drawn per curve of the hardware figure; above it each point is
/// the largest value over a block of consecutive samples.
constexpr int kMaxHardwarePoints = 4000;

/// How positions are drawn: "the x-y plane" (d = 2) or the stated 3D view.
std::string ProjectionNote(int d);

/// Builds every figure (always all of them: a figure whose data is missing or
/// not plottable says so inside the plot). No gnuplot is run here.
std::vector<FigureSpec> BuildFigures(const FigureContext& context);

/// The hardware section's figure: the validation's worst run (the largest
/// commanded wheel speed, or speed for a single integrator), the largest
/// commanded and applied value over the robots at each sample against time,
/// with the profile's limit and the certified bound as horizontal lines; a log
/// y-axis when the values span more than two decades. Says so inside the plot
/// when `result` has no validation.
FigureSpec HardwareSpeedFigure(const RobotProfile& profile, const analysis::HardwareResult& result);

}  // namespace bearing_cert
