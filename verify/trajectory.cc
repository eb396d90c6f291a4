#include "verify/trajectory.h"

#include "lib/errors.h"

namespace bearing_cert {

void TrajectoryOptions::Validate() const {
  if (!(radius >= 0) || !std::isfinite(radius)) throw InputError("--radius must be a finite number >= 0");
}

const TrajectoryClaim* TrajectoryCertificate::Find(const std::string& name) const {
  for (const TrajectoryClaim& c : claims)
    if (c.name == name) return &c;
  return nullptr;
}

TrajectoryCertificate ProveTrajectory(const Formation& f, const CertifyResult& cert, const TrajectoryOptions& options) {
  options.Validate();
  (void)f;
  (void)cert;
  TrajectoryCertificate r;
  r.stop_reason = "work in progress";
  for (const char* n : {"collision_avoided", "converges", "input_bounded", "input_c1"})
    r.claims.push_back({n, Verdict::kInconclusive, "work in progress"});
  return r;
}

}  // namespace bearing_cert
