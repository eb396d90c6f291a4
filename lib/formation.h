// The formation model: target, graph, leaders, initial condition, gains.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "lib/types.h"

namespace bearing_cert {

/// Gains of the control law (2)/(18) with the schedule (3) or (23). Each is
/// optional in a file; Resolve() demands the ones a stage needs.
struct GainSpec {
  std::optional<double> a, b, h, T, T_bar;
};

/// Fully specified gains. T_bar, when present, selects the schedule (23).
struct Gains {
  double a = 0, b = 0, h = 0, T = 0;
  std::optional<double> T_bar;
};

/// A formation problem as read from a file. Positions are stacked:
/// p = col(p_1, ..., p_n) in R^{dn}.
struct Formation {
  std::string name;
  int d = 0;
  VecX target;                  ///< p*
  std::vector<Edge> edges;      ///< each undirected edge once
  std::vector<int> leaders;     ///< sorted, empty = leaderless
  std::optional<VecX> initial;  ///< p(t0)
  GainSpec gains;
  std::optional<double> gamma;  ///< collision radius

  int n() const { return d > 0 ? static_cast<int>(target.size()) / d : 0; }
  int m() const { return static_cast<int>(edges.size()); }
  bool leader_follower() const { return !leaders.empty(); }
  /// Agent indices that are not leaders, ascending.
  std::vector<int> followers() const;
  /// True for agent i a leader.
  std::vector<bool> leader_mask() const;
  /// Indices into R^{dn} of the follower coordinates, ascending.
  std::vector<int> follower_coordinates() const;
};

/// Command-line overrides of the file's gains and gamma.
struct Overrides {
  GainSpec gains;
  std::optional<double> gamma;
};

/// Checks gains and gamma: each finite and > 0, T_bar > T.
/// @throws InputError naming the offending value.
void ValidateGains(const GainSpec& g, const std::optional<double>& gamma);

/// Applies overrides and re-validates the gains (positive, T_bar > T).
/// @throws InputError naming the offending value.
void ApplyOverrides(const Overrides& o, Formation* f);

/// The gains a stage needs, from the file or the overrides.
/// @throws InputError when a gain is missing.
Gains ResolveGains(const Formation& f);

/// The initial condition, required by design/certify/simulate.
/// @throws InputError when the file has no `initial`.
const VecX& RequireInitial(const Formation& f);

/// The collision radius, required by design/certify.
/// @throws InputError when neither the file nor --gamma gives it.
double RequireGamma(const Formation& f);

}  // namespace bearing_cert
