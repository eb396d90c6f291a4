#include "reports/export.h"

#include <gmp.h>
#include <matio.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <limits>
#include <sstream>

#include <unsupported/Eigen/SparseExtra>

#include "lib/bearing_laplacian.h"
#include "lib/control_law.h"
#include "lib/errors.h"
#include "lib/format.h"
#include "reports/versions.h"

namespace bearing_cert {
namespace {

namespace fs = std::filesystem;

using Sparse = Eigen::SparseMatrix<double>;

// The entries that are exactly zero (a projector block of an axis-aligned
// edge has some) are not stored: the .mtx and the .mat hold the same pattern.
Sparse Pruned(Sparse m) {
  m.prune([](Eigen::Index, Eigen::Index, const double& v) { return v != 0.0; });
  m.makeCompressed();
  return m;
}

// A CSV field: 17 significant digits (reads back exactly), an undefined
// value as an empty field, never "nan" (lib/format.h).
std::string CsvNum(double x) { return std::isnan(x) ? "" : FormatNumber(x, 17); }

// "x", "y", "z" for d <= 3, else the coordinate's index.
std::string Axis(int d, int c) { return d <= 3 ? std::string(1, "xyz"[c]) : std::to_string(c); }

// A MAT 5 file written variable by variable; Close() reports a failed write.
class MatFile {
 public:
  explicit MatFile(const std::string& path) : path_(path) {
    // A fixed header (no creation date): the same run writes the same bytes.
    const std::string header = "MATLAB 5.0 MAT-file, written by bearing-cert " + ToolVersion() + " with libmatio";
    mat_ = Mat_CreateVer(path.c_str(), header.c_str(), MAT_FT_MAT5);
    if (mat_ == nullptr) throw InputError(path + ": cannot create the MATLAB file");
  }
  ~MatFile() {
    if (mat_ != nullptr) Mat_Close(mat_);
  }
  MatFile(const MatFile&) = delete;
  MatFile& operator=(const MatFile&) = delete;

  // A dense double matrix (column-major, as Eigen and MATLAB store it).
  void Dense(const char* name, const MatX& m) {
    size_t dims[2] = {static_cast<size_t>(m.rows()), static_cast<size_t>(m.cols())};
    Write(name, Mat_VarCreate(name, MAT_C_DOUBLE, MAT_T_DOUBLE, 2, dims, const_cast<double*>(m.data()),
                              MAT_F_DONT_COPY_DATA));
  }

  // A MATLAB sparse double matrix (compressed sparse column).
  void SparseMatrix(const char* name, const Sparse& m) {
    Sparse c = m;
    c.makeCompressed();
    const auto nnz = static_cast<size_t>(c.nonZeros());
    std::vector<mat_uint32_t> ir(std::max<size_t>(nnz, 1), 0), jc(static_cast<size_t>(c.cols()) + 1, 0);
    for (size_t k = 0; k < nnz; ++k) ir[k] = static_cast<mat_uint32_t>(c.innerIndexPtr()[k]);
    for (Eigen::Index k = 0; k <= c.cols(); ++k) jc[k] = static_cast<mat_uint32_t>(c.outerIndexPtr()[k]);
    std::vector<double> data(c.valuePtr(), c.valuePtr() + nnz);
    data.resize(std::max<size_t>(nnz, 1), 0.0);
    mat_sparse_t sp{};
    sp.nzmax = static_cast<mat_uint32_t>(nnz);
    sp.ir = ir.data();
    sp.nir = static_cast<mat_uint32_t>(nnz);
    sp.jc = jc.data();
    sp.njc = static_cast<mat_uint32_t>(jc.size());
    sp.ndata = static_cast<mat_uint32_t>(nnz);
    sp.data = data.data();
    size_t dims[2] = {static_cast<size_t>(c.rows()), static_cast<size_t>(c.cols())};
    Write(name, Mat_VarCreate(name, MAT_C_SPARSE, MAT_T_DOUBLE, 2, dims, &sp, MAT_F_DONT_COPY_DATA));
  }

  void Close() {
    mat_t* m = mat_;
    mat_ = nullptr;
    if (Mat_Close(m) != 0) throw InputError(path_ + ": cannot finish writing the MATLAB file");
  }

 private:
  void Write(const char* name, matvar_t* var) {
    if (var == nullptr) throw InputError(path_ + ": cannot create the MATLAB variable " + name);
    const int rc = Mat_VarWrite(mat_, var, MAT_COMPRESSION_NONE);
    Mat_VarFree(var);  // MAT_F_DONT_COPY_DATA: frees the header only, not our arrays
    if (rc != 0) throw InputError(path_ + ": cannot write the MATLAB variable " + name);
  }

  std::string path_;
  mat_t* mat_ = nullptr;
};

// target (n×d, one agent per row), edges (m×2, 1-based), leaders (1-based).
void PutFormation(MatFile& mat, const Formation& f) {
  MatX target(f.n(), f.d);
  for (int i = 0; i < f.n(); ++i)
    for (int c = 0; c < f.d; ++c) target(i, c) = f.target[i * f.d + c];
  mat.Dense("target", target);
  MatX edges(f.m(), 2);
  for (int k = 0; k < f.m(); ++k) {
    edges(k, 0) = f.edges[k].i + 1;
    edges(k, 1) = f.edges[k].j + 1;
  }
  mat.Dense("edges", edges);
  if (f.leader_follower()) {
    MatX leaders(1, static_cast<Eigen::Index>(f.leaders.size()));
    for (size_t k = 0; k < f.leaders.size(); ++k) leaders(0, static_cast<Eigen::Index>(k)) = f.leaders[k] + 1;
    mat.Dense("leaders", leaders);
  }
}

void SaveMarket(const Sparse& m, const std::string& dir, const std::string& name, std::vector<std::string>* files) {
  const std::string path = dir + "/" + name;
  if (!Eigen::saveMarket(m, path)) throw InputError(path + ": cannot write the Matrix Market file");
  files->push_back(name);
}

void WriteText(const std::string& dir, const std::string& name, const std::string& text,
               std::vector<std::string>* files, const std::vector<std::string>& inputs = {}) {
  WriteFileAtomic(dir + "/" + name, text, inputs);
  files->push_back(name);
}

bool MantissaEven(double x) {
  std::uint64_t bits = 0;
  std::memcpy(&bits, &x, sizeof bits);
  return (bits & 1U) == 0;
}

}  // namespace

double RationalToDouble(const std::string& s) {
  mpq_t q, a, b;
  mpq_inits(q, a, b, nullptr);
  struct Clear {
    mpq_t *q, *a, *b;
    ~Clear() { mpq_clears(*q, *a, *b, nullptr); }
  } clear{&q, &a, &b};
  if (s.empty() || mpq_set_str(q, s.c_str(), 10) != 0 || mpz_sgn(mpq_denref(q)) == 0)
    throw InputError("flex entry '" + s + "': not a rational number p/q");
  mpq_canonicalize(q);
  const double toward_zero = mpq_get_d(q);  // truncates
  if (!std::isfinite(toward_zero) || mpq_sgn(q) == 0) return toward_zero;
  const double away = std::nextafter(
      toward_zero, mpq_sgn(q) > 0 ? std::numeric_limits<double>::infinity() : -std::numeric_limits<double>::infinity());
  if (!std::isfinite(away)) return toward_zero;
  // Round to nearest, ties to even: compare |q − toward_zero| with |q − away| exactly.
  mpq_set_d(a, toward_zero);
  mpq_sub(a, q, a);
  mpq_abs(a, a);
  mpq_set_d(b, away);
  mpq_sub(b, q, b);
  mpq_abs(b, b);
  const int cmp = mpq_cmp(a, b);
  if (cmp < 0) return toward_zero;
  if (cmp > 0) return away;
  return MantissaEven(toward_zero) ? toward_zero : away;
}

CheckMatrices ComputeCheckMatrices(const Formation& f, const RigidityCertificate& rigidity) {
  CheckMatrices m;
  m.B = Pruned(BearingLaplacianSparse<double>(f.d, f.target, f.edges, Weighting::kUnit));
  m.B_w = Pruned(BearingLaplacianSparse<double>(f.d, f.target, f.edges, Weighting::kInverseLength));
  if (f.leader_follower()) {
    const std::vector<int> ff = f.follower_coordinates();
    m.B_ff = Pruned(PrincipalSubmatrix(m.B, ff));
    m.B_w_ff = Pruned(PrincipalSubmatrix(m.B_w, ff));
  }
  if (rigidity.verdict == Verdict::kRefuted && !rigidity.flex.empty()) {
    m.flex = rigidity.flex;
    m.flex_values.resize(static_cast<Eigen::Index>(m.flex.size()));
    for (size_t q = 0; q < m.flex.size(); ++q)
      m.flex_values[static_cast<Eigen::Index>(q)] = RationalToDouble(m.flex[q]);
  }
  return m;
}

std::vector<std::string> WriteCheckExport(const Formation& f, const CheckCertificate& check, const std::string& dir) {
  const CheckMatrices m = ComputeCheckMatrices(f, check.rigidity);
  std::vector<std::string> files;
  SaveMarket(m.B, dir, "B.mtx", &files);
  SaveMarket(m.B_w, dir, "B_w.mtx", &files);
  if (f.leader_follower()) {
    SaveMarket(m.B_ff, dir, "B_ff.mtx", &files);
    SaveMarket(m.B_w_ff, dir, "B_w_ff.mtx", &files);
  }
  if (!m.flex.empty()) {
    std::ostringstream csv;
    csv << "coordinate,agent,axis,exact,value\n";
    for (size_t q = 0; q < m.flex.size(); ++q) {
      const int agent = static_cast<int>(q) / f.d, c = static_cast<int>(q) % f.d;
      csv << q << ',' << agent << ',' << Axis(f.d, c) << ',' << m.flex[q] << ','
          << CsvNum(m.flex_values[static_cast<Eigen::Index>(q)]) << '\n';
    }
    WriteText(dir, "flex.csv", csv.str(), &files);
  }
  MatFile mat(dir + "/matrices.mat");
  mat.SparseMatrix("B", m.B);
  mat.SparseMatrix("B_w", m.B_w);
  if (f.leader_follower()) {
    mat.SparseMatrix("B_ff", m.B_ff);
    mat.SparseMatrix("B_w_ff", m.B_w_ff);
  }
  if (!m.flex.empty()) mat.Dense("flex", m.flex_values);
  PutFormation(mat, f);
  mat.Close();
  files.emplace_back("matrices.mat");
  return files;
}

MatX InputVectors(const Formation& f, const analysis::SimulationResult& r) {
  const int d = f.d, n = f.n();
  const FeedbackKernel kernel(f);
  MatX u(static_cast<Eigen::Index>(r.rows.size()), static_cast<Eigen::Index>(d) * n);
  VecX F(d * n);
  for (size_t k = 0; k < r.rows.size(); ++k) {
    const analysis::TrajectoryRow& row = r.rows[k];
    const VecX delta = row.p - f.target;
    kernel.Eval(delta.data(), F.data());
    for (int i = 0; i < n; ++i) {
      const double norm = i < static_cast<int>(row.u_agent.size()) ? row.u_agent[i] : 0.0;
      const double fn = F.segment(i * d, d).norm();
      for (int c = 0; c < d; ++c) {
        double& out = u(static_cast<Eigen::Index>(k), i * d + c);
        const double dir = F[i * d + c];
        if (norm == 0.0)
          out = 0.0;
        else if (!(fn > 0.0) || !std::isfinite(fn))
          out = std::numeric_limits<double>::quiet_NaN();  // the direction was lost to rounding
        else
          out = dir == 0.0 ? 0.0 : norm * (dir / fn);
      }
    }
  }
  return u;
}

std::vector<std::string> WriteSimulationExport(const Formation& f, const analysis::SimulationResult& r,
                                               const std::string& dir, const std::string& input) {
  std::vector<std::string> files;
  analysis::WriteTrajectoryCsv(r, f.d, dir, input);
  files.emplace_back("trajectory.csv");
  const int d = f.d, n = f.n();
  const auto N = static_cast<Eigen::Index>(r.rows.size());
  const MatX u = InputVectors(f, r);
  std::ostringstream csv;
  csv << "phase,t,t_remaining,s";
  for (int i = 0; i < n; ++i)
    for (int c = 0; c < d; ++c) csv << ",u" << i << "_" << Axis(d, c);
  csv << '\n';
  for (Eigen::Index k = 0; k < N; ++k) {
    const analysis::TrajectoryRow& row = r.rows[static_cast<size_t>(k)];
    csv << row.phase << ',' << CsvNum(row.t) << ',' << CsvNum(row.t_remaining) << ',' << CsvNum(row.s);
    for (Eigen::Index q = 0; q < u.cols(); ++q) csv << ',' << CsvNum(u(k, q));
    csv << '\n';
  }
  WriteText(dir, "inputs.csv", csv.str(), &files, input.empty() ? std::vector<std::string>{} : std::vector{input});

  MatX t(N, 1), p(N, static_cast<Eigen::Index>(d) * n), u_agent(N, n), u_norm(N, 1), delta_norm(N, 1),
      min_distance(N, 1), t_remaining(N, 1), s(N, 1);
  for (Eigen::Index k = 0; k < N; ++k) {
    const analysis::TrajectoryRow& row = r.rows[static_cast<size_t>(k)];
    t(k, 0) = row.t;
    p.row(k) = row.p.transpose();
    for (int i = 0; i < n; ++i)
      u_agent(k, i) =
          i < static_cast<int>(row.u_agent.size()) ? row.u_agent[i] : std::numeric_limits<double>::quiet_NaN();
    u_norm(k, 0) = row.u_norm;
    delta_norm(k, 0) = row.delta_norm;
    min_distance(k, 0) = row.min_distance;
    t_remaining(k, 0) = row.t_remaining;
    s(k, 0) = row.s;
  }
  MatFile mat(dir + "/trajectory.mat");
  mat.Dense("t", t);
  mat.Dense("p", p);
  mat.Dense("u", u);
  mat.Dense("u_agent", u_agent);
  mat.Dense("u_norm", u_norm);
  mat.Dense("delta_norm", delta_norm);
  mat.Dense("min_distance", min_distance);
  mat.Dense("t_remaining", t_remaining);
  mat.Dense("s", s);
  PutFormation(mat, f);
  mat.Close();
  files.emplace_back("trajectory.mat");
  return files;
}

OutputDirectory::OutputDirectory(const std::string& flag, const std::string& dir, bool force,
                                 const std::vector<std::string>& inputs, const std::string& subcommand)
    : flag_(flag), dir_(dir) {
  while (dir_.size() > 1 && dir_.back() == '/') dir_.pop_back();
  if (dir_.empty()) throw InputError(flag_ + ": an empty path is not an output directory");
  try {
    staged_ = std::make_unique<StagedDirectory>(dir_, force, inputs, subcommand);
  } catch (const InputError& e) {
    throw InputError(flag_ + " " + e.what());
  }
}

void OutputDirectory::Commit() {
  try {
    staged_->Commit();
  } catch (const InputError& e) {
    throw InputError(flag_ + " " + e.what());
  }
}

void RequireSeparateOutputs(const std::string& flag_a, const std::string& a, const std::string& flag_b,
                            const std::string& b) {
  if (a.empty() || b.empty()) return;
  auto resolved = [](const std::string& p) {
    std::error_code ec;
    fs::path r = fs::weakly_canonical(fs::absolute(p, ec), ec);
    if (ec) r = fs::absolute(p, ec).lexically_normal();
    if (r.has_relative_path() && !r.has_filename()) r = r.parent_path();
    return r;
  };
  auto within = [](const fs::path& inner, const fs::path& outer) {
    auto ii = inner.begin();
    for (auto oi = outer.begin(); oi != outer.end(); ++oi, ++ii)
      if (ii == inner.end() || *ii != *oi) return false;
    return true;
  };
  const fs::path ra = resolved(a), rb = resolved(b);
  if (within(ra, rb) || within(rb, ra))
    throw InputError(flag_a + " " + a + " and " + flag_b + " " + b +
                     ": name the same directory or one inside the other; give two separate directories");
}

}  // namespace bearing_cert
