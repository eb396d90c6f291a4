// certify --retarget (issue 21, item 11): a leaderless start that misses the
// target's centroid or scale by rounding is certified against p*' =
// centroid(p0) + (s0/s*)(p* - centroid(p*)), every target quantity enclosed
// for p*' (checked against 50-digit values), and `hardware` does the same.
#include <catch2/catch.hpp>

#include "analysis/hardware.h"
#include "lib/errors.h"
#include "lib/formation_io.h"
#include "lib/problem.h"
#include "reports/hardware_render.h"
#include "tests/support/high_precision.h"
#include "verify/certify.h"

namespace bc = bearing_cert;

namespace {

std::string Path(const std::string& name) { return std::string(BC_SOURCE_DIR) + "/examples/" + name; }

// The cube with its start scaled by 0.9 and shifted by 0.3 (decimal: neither
// centroid nor scale is the target's, exactly).
bc::Problem MovedCube() {
  bc::Problem p = bc::ResolveProblem(bc::LoadSource(Path("cube.json")), {}, bc::Needs::kTarget);
  bc::VecX p0 = *p.source.formation.initial;
  for (Eigen::Index i = 0; i < p0.size(); ++i) p0[i] = 0.9 * p0[i] + 0.3;
  p.source.formation.initial = p0;
  return p;
}

bool In(const bc::Interval& iv, const bc_test::Big& x) {
  return bc_test::Big(iv.lower()) <= x && x <= bc_test::Big(iv.upper());
}

}  // namespace

TEST_CASE("certify --retarget: the moved cube is certified for p*', with enclosures of p*''s quantities",
          "[certify][retarget]") {
  const bc::Formation f = MovedCube().formation();
  const bc::SpectrumResult s = bc::ComputeSpectrum(f);
  const bc::CertifyResult plain = bc::Certify(f, s);
  CHECK(plain.conclusion == bc::Verdict::kRefuted);  // centroid and scale miss p*'s by rounding
  bc::CertifyOptions o;
  o.retarget = true;
  const bc::CertifyResult r = bc::Certify(f, s, o);
  CHECK(r.retargeted);
  CHECK_FALSE(r.normalized);
  CHECK(r.retarget_note.find("p*'") != std::string::npos);
  for (const bc::CertifiedCondition& c : r.conditions) {
    INFO(c.name << ": " << c.note);
    CHECK(c.verdict == bc::Verdict::kVerified);
  }
  CHECK(r.conclusion == bc::Verdict::kVerified);

  // 50-digit references for p*' = centroid(p0) + (s0/s*)(p* - centroid(p*)).
  using bc_test::Big;
  const std::vector<Big> p0 = bc_test::ToBig(*f.initial), ps = bc_test::ToBig(f.target);
  const std::vector<Big> pt = bc_test::HpNormalisedStart(f.d, ps, p0);
  const Big rho = bc_test::HpScale(f.d, p0) / bc_test::HpScale(f.d, ps);
  CHECK(In(r.retarget_scale, rho));
  CHECK(In(r.scalars.dmin, bc_test::HpMinDistance(f.d, pt)));
  CHECK(In(r.scalars.s_star, bc_test::HpScale(f.d, pt)));
  Big dd = 0;
  for (size_t i = 0; i < p0.size(); ++i) dd += (p0[i] - pt[i]) * (p0[i] - pt[i]);
  CHECK(In(r.scalars.delta0, sqrt(dd)));
  // λ_{d+2}(B*_w) of p*' is that of p* divided by s0/s*.
  const bc_test::HpSpectrum hs = bc_test::ComputeHpSpectrum(f);
  const Big h(bc::ResolveGains(f).h);
  CHECK(In(r.scalars.b_sharp_bounded, 1 / (h * (hs.lambda_w / rho))));  // b > 1/(h lambda_w(p*'))
}

TEST_CASE("certify --retarget: exact preconditions keep p*, and --normalize excludes it", "[certify][retarget]") {
  const bc::Formation f = bc::ResolveProblem(bc::LoadSource(Path("cube.json")), {}, bc::Needs::kTarget).formation();
  const bc::SpectrumResult s = bc::ComputeSpectrum(f);
  bc::CertifyOptions o;
  o.retarget = true;
  const bc::CertifyResult r = bc::Certify(f, s, o);
  CHECK(r.retargeted);
  CHECK(r.retarget_scale.lower() == 1);
  CHECK(r.retarget_scale.upper() == 1);
  CHECK(r.conclusion == bc::Certify(f, s).conclusion);
  o.normalize = true;
  CHECK_THROWS_AS(bc::Certify(f, s, o), bc::InputError);
}

TEST_CASE("hardware on a leaderless formation certifies for p*' and says so", "[hardware_render][retarget]") {
  const bc::Problem problem = MovedCube();
  const bc::ProfileSource ps = bc::LoadRobotProfile(Path("quadrotor.profile.json"));
  bearing_cert::analysis::HardwareOptions o;
  o.validate = false;
  const bearing_cert::analysis::HardwareResult r = bearing_cert::analysis::RunHardware(problem, ps.profile, o);
  CHECK(r.retargeted);
  CHECK(r.certificate.certificate.retargeted);
  for (const char* name : {"centroid", "scale"}) {
    const bc::HardwareRequirement* q = r.certificate.Find(name);
    REQUIRE(q);
    CHECK(q->verdict == bc::Verdict::kVerified);
  }
  CHECK(r.certificate.verdict != bc::Verdict::kRefuted);
  const std::string text = bc::HardwareText(problem.formation(), ps, r);
  CHECK(text.find("certified for p*', the target moved to the start's centroid and scale") != std::string::npos);
  const nlohmann::json j = bc::HardwareJson(problem.formation(), ps, r);
  CHECK(j.at("target").at("retargeted") == true);
  CHECK(j.at("target").at("certified_for") == "p*'");
}
