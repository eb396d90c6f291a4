// Matrices and trajectories out: `check --export DIR` and `simulate --export
// DIR` write Matrix Market files (Eigen's SparseExtra), CSV and one MATLAB
// MAT 5 file (libmatio) that `load` reads in MATLAB or Octave. The
// --out/--export directory rule (created atomically, refused when it exists
// unless --force, which replaces only a directory bearing-cert wrote) is
// OutputDirectory, on top of lib/safe_output.h's StagedDirectory.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Sparse>

#include "analysis/simulate.h"
#include "lib/formation.h"
#include "lib/safe_output.h"
#include "verify/certify.h"

namespace bearing_cert {

/// The matrices of `check --export`, at the target p*: B* (paper §II) and
/// B*_w (docs/theory.md §4, edge weights 1/‖e*_k‖), both from
/// lib/bearing_laplacian.h with the entries that are exactly zero dropped;
/// with leaders also the follower blocks B*_ff and (B*_w)_ff of (1).
struct CheckMatrices {
  Eigen::SparseMatrix<double> B, B_w;
  Eigen::SparseMatrix<double> B_ff, B_w_ff;  ///< 0×0 when leaderless
  /// The exact rational flex of a refuted rigidity (one entry per coordinate
  /// of R^{dn}), and each entry rounded to the nearest double. Empty otherwise.
  std::vector<std::string> flex;
  VecX flex_values;
};

/// B*, B*_w, the follower blocks and the flex of `check`.
CheckMatrices ComputeCheckMatrices(const Formation& f, const RigidityCertificate& rigidity);

/// The exact rational "p/q" (or integer) rounded to the nearest double.
/// @throws InputError when `s` is not a rational number.
double RationalToDouble(const std::string& s);

/// Writes into the existing directory `dir`: B.mtx, B_w.mtx, with leaders
/// B_ff.mtx and B_w_ff.mtx (Matrix Market coordinate real general, 1-based,
/// 17 significant digits), flex.csv when rigidity is refuted (coordinate,
/// agent, axis, exact, value), and matrices.mat holding B, B_w, B_ff, B_w_ff
/// (MATLAB sparse), flex (dn×1), target (n×d), edges (m×2, 1-based), leaders
/// (1-based, when present).
/// @return the names of the files written, in order.
/// @throws InputError when a file cannot be written.
std::vector<std::string> WriteCheckExport(const Formation& f, const CheckCertificate& check, const std::string& dir);

/// The input u_i of every recorded row as a vector: its norm ‖u_i‖ is the
/// simulation's (exact, from ln k + ln ‖F_i‖, so an unbounded input is not
/// lost), its direction that of F_i(p − p*) evaluated from the recorded
/// positions p. Where p − p* has rounded to a δ whose F_i is exactly zero
/// although ‖u_i‖ > 0 (‖δ‖ below the rounding of p*), the direction is unknown
/// and the entries are NaN. Rows × dn, row-major by agent (u_0x, u_0y, ...).
MatX InputVectors(const Formation& f, const analysis::SimulationResult& r);

/// Writes into the existing directory `dir`: trajectory.csv (as `simulate
/// --out`), inputs.csv (t, then u_i per agent and axis) and trajectory.mat
/// holding t (N×1), p (N×dn), u (N×dn), u_agent (N×n, ‖u_i‖), u_norm,
/// delta_norm, min_distance, t_remaining, s (N×1 each), target (n×d), edges
/// (m×2, 1-based), leaders (1-based, when present).
/// @param input the formation file, never written over
/// @return the names of the files written, in order.
std::vector<std::string> WriteSimulationExport(const Formation& f, const analysis::SimulationResult& r,
                                               const std::string& dir, const std::string& input);

/// The one rule of every --out/--export directory: checked when constructed
/// (before any long computation), written into a staging directory beside it
/// (stamped with kOutputStamp), renamed into place by Commit(). An existing
/// DIR is refused unless `force`, which replaces only a directory
/// bearing-cert wrote (see StagedDirectory). Messages start with the flag:
/// "--export DIR: already exists: pass --force to replace it".
class OutputDirectory {
 public:
  /// @throws InputError (one line) when DIR may not be written.
  OutputDirectory(const std::string& flag, const std::string& dir, bool force, const std::vector<std::string>& inputs,
                  const std::string& subcommand);
  /// The staging directory to write into.
  const std::string& staging() const { return staged_->path(); }
  /// DIR as given, without trailing slashes: where the files will be.
  const std::string& dir() const { return dir_; }
  /// Renames the staging directory into place. @throws InputError
  void Commit();

 private:
  std::string flag_, dir_;
  std::unique_ptr<StagedDirectory> staged_;
};

/// Refuses two output directories of one run that are the same or one
/// inside the other (`--out a --export a/b`): committing one would replace
/// or hide the other. @throws InputError naming both flags.
void RequireSeparateOutputs(const std::string& flag_a, const std::string& a, const std::string& flag_b,
                            const std::string& b);

}  // namespace bearing_cert
