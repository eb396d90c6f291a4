// Tests of reports/export.h: the MATLAB file read back with libmatio and the
// Matrix Market files with Eigen's loadMarket hold the B*, B*_w and follower
// blocks the library computes, entry by entry; the flex of a non-rigid
// formation is in the null space of B*; the trajectory file holds the rows.
#include "reports/export.h"

#include <matio.h>
#include <stdlib.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>

#include <catch2/catch.hpp>
#include <unsupported/Eigen/SparseExtra>

#include "analysis/simulate.h"
#include "lib/bearing_laplacian.h"
#include "lib/control_law.h"
#include "lib/errors.h"
#include "lib/formation_io.h"
#include "lib/spectrum.h"
#include "verify/exact_rigidity.h"

namespace bc = bearing_cert;
namespace an = bearing_cert::analysis;
namespace fs = std::filesystem;

namespace {

bc::Formation Example(const char* name) { return bc::LoadFormation(std::string(BC_SOURCE_DIR) + "/examples/" + name); }

struct TempDir {
  std::string dir;
  TempDir() {
    std::string tmpl = (fs::temp_directory_path() / "bc_export_test_XXXXXX").string();
    REQUIRE(::mkdtemp(tmpl.data()) != nullptr);
    dir = tmpl;
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(dir, ec);
  }
};

// A MAT file opened read-only; Read() returns a variable (nullptr when absent).
struct MatReader {
  mat_t* mat = nullptr;
  explicit MatReader(const std::string& path) : mat(Mat_Open(path.c_str(), MAT_ACC_RDONLY)) {
    REQUIRE(mat != nullptr);
    CHECK(Mat_GetVersion(mat) == MAT_FT_MAT5);
  }
  ~MatReader() { Mat_Close(mat); }
  using Var = std::unique_ptr<matvar_t, void (*)(matvar_t*)>;
  Var Read(const char* name) const { return Var(Mat_VarRead(mat, name), Mat_VarFree); }
};

// A MATLAB sparse double variable as a dense matrix.
bc::MatX SparseVar(const MatReader& m, const char* name) {
  INFO(name);
  const MatReader::Var v = m.Read(name);
  REQUIRE(v != nullptr);
  REQUIRE(v->class_type == MAT_C_SPARSE);
  REQUIRE(v->data_type == MAT_T_DOUBLE);
  REQUIRE(v->rank == 2);
  const auto* sp = static_cast<const mat_sparse_t*>(v->data);
  bc::MatX out = bc::MatX::Zero(static_cast<Eigen::Index>(v->dims[0]), static_cast<Eigen::Index>(v->dims[1]));
  const auto* values = static_cast<const double*>(sp->data);
  REQUIRE(sp->njc == v->dims[1] + 1);
  for (size_t c = 0; c < v->dims[1]; ++c)
    for (mat_uint32_t k = sp->jc[c]; k < sp->jc[c + 1]; ++k)
      out(static_cast<Eigen::Index>(sp->ir[k]), static_cast<Eigen::Index>(c)) = values[k];
  return out;
}

// A dense double variable.
bc::MatX DenseVar(const MatReader& m, const char* name) {
  INFO(name);
  const MatReader::Var v = m.Read(name);
  REQUIRE(v != nullptr);
  REQUIRE(v->class_type == MAT_C_DOUBLE);
  REQUIRE(v->rank == 2);
  const auto rows = static_cast<Eigen::Index>(v->dims[0]), cols = static_cast<Eigen::Index>(v->dims[1]);
  return Eigen::Map<const bc::MatX>(static_cast<const double*>(v->data), rows, cols);
}

bc::MatX Market(const std::string& path) {
  Eigen::SparseMatrix<double> m;
  REQUIRE(Eigen::loadMarket(m, path));
  return bc::MatX(m);
}

// Entry by entry, exactly: the exporter stores the doubles the library computes.
void RequireSame(const bc::MatX& got, const bc::MatX& want, const std::string& what) {
  INFO(what);
  REQUIRE(got.rows() == want.rows());
  REQUIRE(got.cols() == want.cols());
  for (Eigen::Index r = 0; r < want.rows(); ++r)
    for (Eigen::Index c = 0; c < want.cols(); ++c) {
      INFO("entry (" << r << ", " << c << ")");
      REQUIRE(got(r, c) == want(r, c));
    }
}

bc::CheckCertificate RigidityOnly(const bc::Formation& f) {
  bc::CheckCertificate c;
  c.rigidity = bc::CertifyRigidity(f);
  return c;
}

// Exports `name` and checks every matrix against lib/bearing_laplacian.h.
void CheckExample(const char* name, bool leaders) {
  INFO(name);
  const bc::Formation f = Example(name);
  REQUIRE(f.leader_follower() == leaders);
  TempDir t;
  const std::vector<std::string> files = bc::WriteCheckExport(f, RigidityOnly(f), t.dir);
  const bc::MatX B = bc::BearingLaplacianDense<double>(f.d, f.target, f.edges);
  const bc::MatX Bw = bc::BearingLaplacianDense<double>(f.d, f.target, f.edges, bc::Weighting::kInverseLength);
  const MatReader mat(t.dir + "/matrices.mat");
  RequireSame(SparseVar(mat, "B"), B, "B in matrices.mat");
  RequireSame(SparseVar(mat, "B_w"), Bw, "B_w in matrices.mat");
  RequireSame(Market(t.dir + "/B.mtx"), B, "B.mtx");
  RequireSame(Market(t.dir + "/B_w.mtx"), Bw, "B_w.mtx");
  CHECK(B.norm() > 0);
  CHECK((B - Bw).norm() > 0);  // the weights 1/||e*_k|| are not all 1
  if (leaders) {
    const std::vector<int> ff = f.follower_coordinates();
    const bc::MatX Bff = bc::PrincipalSubmatrix<double>(B, ff), Bwff = bc::PrincipalSubmatrix<double>(Bw, ff);
    RequireSame(SparseVar(mat, "B_ff"), Bff, "B_ff in matrices.mat");
    RequireSame(SparseVar(mat, "B_w_ff"), Bwff, "B_w_ff in matrices.mat");
    RequireSame(Market(t.dir + "/B_ff.mtx"), Bff, "B_ff.mtx");
    RequireSame(Market(t.dir + "/B_w_ff.mtx"), Bwff, "B_w_ff.mtx");
    const bc::MatX L = DenseVar(mat, "leaders");
    REQUIRE(L.size() == static_cast<Eigen::Index>(f.leaders.size()));
    for (size_t k = 0; k < f.leaders.size(); ++k) CHECK(L(static_cast<Eigen::Index>(k)) == f.leaders[k] + 1);
  } else {
    CHECK(mat.Read("B_ff") == nullptr);
    CHECK(!fs::exists(t.dir + "/B_ff.mtx"));
  }
  CHECK(mat.Read("flex") == nullptr);  // rigid: no flex
  CHECK(!fs::exists(t.dir + "/flex.csv"));
  // target n×d (one agent per row), edges m×2 and 1-based, as MATLAB indexes.
  const bc::MatX target = DenseVar(mat, "target");
  REQUIRE(target.rows() == f.n());
  REQUIRE(target.cols() == f.d);
  for (int i = 0; i < f.n(); ++i)
    for (int c = 0; c < f.d; ++c) CHECK(target(i, c) == f.target[i * f.d + c]);
  const bc::MatX edges = DenseVar(mat, "edges");
  REQUIRE(edges.rows() == f.m());
  REQUIRE(edges.cols() == 2);
  for (int k = 0; k < f.m(); ++k) {
    CHECK(edges(k, 0) == f.edges[k].i + 1);
    CHECK(edges(k, 1) == f.edges[k].j + 1);
  }
  std::vector<std::string> want = {"B.mtx", "B_w.mtx"};
  if (leaders) want.insert(want.end(), {"B_ff.mtx", "B_w_ff.mtx"});
  want.emplace_back("matrices.mat");
  CHECK(files == want);
}

}  // namespace

TEST_CASE("check export: matrices.mat and the .mtx files hold the library's B*, B*_w", "[reports][export]") {
  CheckExample("cube.json", false);
  CheckExample("six_robots.json", true);
}

TEST_CASE("check export: the flex of the box satisfies B* v = 0", "[reports][export]") {
  const bc::Formation f = Example("box_not_rigid.json");
  const bc::CheckCertificate c = RigidityOnly(f);
  REQUIRE(c.rigidity.verdict == bc::Verdict::kRefuted);
  REQUIRE(c.rigidity.flex.size() == static_cast<size_t>(f.d * f.n()));
  TempDir t;
  const std::vector<std::string> files = bc::WriteCheckExport(f, c, t.dir);
  CHECK(std::find(files.begin(), files.end(), "flex.csv") != files.end());
  const MatReader mat(t.dir + "/matrices.mat");
  const bc::MatX v = DenseVar(mat, "flex");
  REQUIRE(v.rows() == f.d * f.n());
  REQUIRE(v.cols() == 1);
  const bc::MatX B = SparseVar(mat, "B");
  CHECK(v.norm() > 0.5);
  CHECK((B * v).norm() <= 1e-12 * B.norm() * v.norm());
  const bc::MatX B_lib = bc::BearingLaplacianDense<double>(f.d, f.target, f.edges);
  CHECK((B_lib * v).norm() <= 1e-12 * B_lib.norm() * v.norm());
  // Not a translation: some agent moves differently from agent 0.
  bool differs = false;
  for (int i = 1; i < f.n(); ++i) differs = differs || (v.middleRows(i * f.d, f.d) - v.topRows(f.d)).norm() > 0.5;
  CHECK(differs);
  // flex.csv: the exact strings of the certificate, then the doubles of the .mat.
  std::ifstream in(t.dir + "/flex.csv");
  std::string line;
  std::getline(in, line);
  CHECK(line == "coordinate,agent,axis,exact,value");
  for (size_t q = 0; q < c.rigidity.flex.size(); ++q) {
    REQUIRE(std::getline(in, line));
    const std::string want_prefix = std::to_string(q) + "," + std::to_string(q / f.d) + "," +
                                    std::string(1, "xyz"[q % f.d]) + "," + c.rigidity.flex[q] + ",";
    CHECK(line.rfind(want_prefix, 0) == 0);
    CHECK(std::stod(line.substr(want_prefix.size())) == v(static_cast<Eigen::Index>(q)));
  }
}

TEST_CASE("RationalToDouble rounds the exact rational to the nearest double", "[reports][export]") {
  CHECK(bc::RationalToDouble("1/3") == 1.0 / 3.0);
  CHECK(bc::RationalToDouble("-2/4") == -0.5);
  CHECK(bc::RationalToDouble("0") == 0.0);
  CHECK(bc::RationalToDouble("7") == 7.0);
  CHECK(bc::RationalToDouble("-1/10") == -0.1);
  // 2^53 + 1 and 2^53 + 3 are ties: to even.
  CHECK(bc::RationalToDouble("9007199254740993") == 9007199254740992.0);
  CHECK(bc::RationalToDouble("9007199254740995") == 9007199254740996.0);
  // Just above the tie: up (truncation alone would give 2^53).
  CHECK(bc::RationalToDouble("18014398509481987/2") == 9007199254740994.0);
  CHECK_THROWS_AS(bc::RationalToDouble("abc"), bc::InputError);
  CHECK_THROWS_AS(bc::RationalToDouble("1/0"), bc::InputError);
  CHECK_THROWS_AS(bc::RationalToDouble(""), bc::InputError);
}

TEST_CASE("simulation export: trajectory.mat holds t, p, u of every row", "[reports][export]") {
  const bc::Formation f = Example("cube.json");
  const bc::SpectrumResult s = bc::ComputeSpectrum(f);
  an::SimulateOptions o;
  o.grid = 20;
  const an::SimulationResult r = an::Simulate(f, s, o);
  REQUIRE(r.rows.size() > 20);
  TempDir t;
  const std::vector<std::string> files = bc::WriteSimulationExport(f, r, t.dir, "");
  CHECK(files == std::vector<std::string>{"trajectory.csv", "inputs.csv", "trajectory.mat"});
  const MatReader mat(t.dir + "/trajectory.mat");
  const auto N = static_cast<Eigen::Index>(r.rows.size());
  const bc::MatX tt = DenseVar(mat, "t"), p = DenseVar(mat, "p"), u = DenseVar(mat, "u");
  const bc::MatX ua = DenseVar(mat, "u_agent"), trem = DenseVar(mat, "t_remaining");
  REQUIRE(tt.rows() == N);
  REQUIRE(p.rows() == N);
  REQUIRE(p.cols() == f.d * f.n());
  REQUIRE(u.rows() == N);
  REQUIRE(u.cols() == f.d * f.n());
  REQUIRE(ua.cols() == f.n());
  const bc::MatX uv = bc::InputVectors(f, r);
  for (Eigen::Index k = 0; k < N; ++k) {
    const an::TrajectoryRow& row = r.rows[static_cast<size_t>(k)];
    CHECK(tt(k, 0) == row.t);
    CHECK(trem(k, 0) == row.t_remaining);
    for (Eigen::Index q = 0; q < p.cols(); ++q) CHECK(p(k, q) == row.p[q]);
    for (int i = 0; i < f.n(); ++i) {
      CHECK(ua(k, i) == row.u_agent[i]);
      const bc::VecX ui = u.row(k).segment(i * f.d, f.d).transpose();
      if (ui.allFinite()) CHECK(std::abs(ui.norm() - row.u_agent[i]) <= 1e-12 * row.u_agent[i]);
      for (int c = 0; c < f.d; ++c) {
        const double a = ui[c], b = uv(k, i * f.d + c);
        CHECK(((std::isnan(a) && std::isnan(b)) || a == b));
      }
    }
  }
  // The first row: u = k(t0) F(p0 - p*) with k(t0) = a + b h / T, from scratch.
  const bc::FeedbackKernel K(f);
  const bc::VecX F = K(bc::VecX(r.rows.front().p - f.target));
  const double k0 = 0.2 + 5.0 * 5.0 / 4.0;
  CHECK((u.row(0).transpose() - k0 * F).norm() <= 1e-12 * k0 * F.norm());
  // inputs.csv: phase, t, t_remaining, s, then u_i per axis.
  std::ifstream in(t.dir + "/inputs.csv");
  std::string header;
  std::getline(in, header);
  CHECK(header.rfind("phase,t,t_remaining,s,u0_x,u0_y,u0_z,u1_x", 0) == 0);
  size_t lines = 0;
  for (std::string line; std::getline(in, line);) ++lines;
  CHECK(lines == r.rows.size());
}

TEST_CASE("OutputDirectory: the --out rule with the flag in every message", "[reports][export]") {
  TempDir t;
  const std::string dir = t.dir + "/out";
  {
    bc::OutputDirectory out("--export", dir + "/", false, {}, "check");
    CHECK(out.dir() == dir);
    std::ofstream(out.staging() + "/a.txt") << "a";
    CHECK(!fs::exists(dir));  // nothing in place before Commit()
    out.Commit();
  }
  CHECK(fs::is_regular_file(dir + "/a.txt"));
  CHECK(bc::IsStampedOutput(dir));
  auto message = [](const auto& make) {
    try {
      make();
    } catch (const bc::InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  CHECK(message([&] { bc::OutputDirectory("--export", dir, false, {}, "check"); }) ==
        "--export " + dir + ": already exists: pass --force to replace it");
  CHECK(message([&] { bc::OutputDirectory("--out", "", false, {}, "simulate"); }) ==
        "--out: an empty path is not an output directory");
  {
    bc::OutputDirectory again("--export", dir, true, {}, "check");  // stamped: replaceable
    again.Commit();
  }
  CHECK(!fs::exists(dir + "/a.txt"));
  {
    bc::OutputDirectory abandoned("--export", t.dir + "/never", false, {}, "check");
    CHECK(fs::is_directory(abandoned.staging()));
  }
  CHECK(!fs::exists(t.dir + "/never"));
  size_t entries = 0;
  for (const auto& e : fs::directory_iterator(t.dir)) entries += e.path().filename() == "out" ? 0 : 1;
  CHECK(entries == 0);  // no staging directory left behind
  CHECK_THROWS_AS(bc::RequireSeparateOutputs("--out", dir, "--export", dir + "/sub"), bc::InputError);
  CHECK_THROWS_AS(bc::RequireSeparateOutputs("--out", dir + "/", "--export", dir), bc::InputError);
  CHECK_NOTHROW(bc::RequireSeparateOutputs("--out", dir + "a", "--export", dir + "b"));
}
