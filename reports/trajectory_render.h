// Rendering of the trajectory certificate (verify/trajectory.h) as JSON and
// as text: the one place `prove` and `certify --trajectory` take it from.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "lib/formation.h"
#include "verify/certify.h"
#include "verify/trajectory.h"

namespace bearing_cert {

/// The certificate's keys of the output contract (docs/schema/prove.json,
/// `$defs/certificate`): schedule, leaderless, retargeted, target, radius,
/// claims, min_distance, peak_input, peak_agent_input, delta_at_T, basin,
/// steps, completed, stop_reason, conclusion and the tube's rows. No
/// durations: the caller puts TrajectoryCertificate::seconds under `timing`.
nlohmann::json TrajectoryJson(const TrajectoryCertificate& t);

/// The readable report of the same: what the claims are about (start set,
/// target), each claim's verdict and evidence, the certified enclosures
/// (outward-rounded) beside the tube centre's estimates, the basin, the steps
/// and why the tube stopped.
std::string TrajectoryText(const TrajectoryCertificate& t);

/// The `prove` object (docs/schema/prove.json) without the envelope and
/// `timing`: the formation's name and sizes, the gains and gamma, the
/// condition certificate's theorem and conclusion, and TrajectoryJson(t).
nlohmann::json ProveJson(const Formation& f, const Gains& gains, double gamma, const CertifyResult& cert,
                         const TrajectoryCertificate& t);
/// The `prove` report: the formation, the gains, the condition certificate's
/// conclusion in one line, then TrajectoryText(t).
std::string ProveText(const Formation& f, const Gains& gains, double gamma, const CertifyResult& cert,
                      const TrajectoryCertificate& t);

/// "p*" or "p*'": the target the convergence claim is about.
const char* TrajectoryTarget(const TrajectoryCertificate& t);

}  // namespace bearing_cert
