#include "analysis/pipeline.h"

#include "lib/errors.h"
#include "lib/geometry.h"

namespace bearing_cert {

Assessment Assess(const Problem& problem, const AssessOptions& o) {
  const Formation& f = problem.formation();
  const bool control = o.design || o.certificate || o.simulation;
  if (control && problem.needs != Needs::kControl)
    throw std::logic_error("Assess: design, certify and simulate need a Problem resolved with Needs::kControl");
  // Every input check first.
  if (o.certificate || o.design) ValidateCertifyInput(f, o.certify);
  if (o.simulation) o.simulate.Validate();
  auto progress = [&](const std::string& what) {
    if (o.progress) o.progress(what);
  };

  Assessment a;
  progress("spectrum of B*");
  // `check` alone needs no weighted spectrum for a decision: on the sparse
  // path its λ_w enclosure comes from λ_{d+2}'s and ‖B*‖ is bounded by ‖H‖²,
  // which saves three of its five factorisations (docs/theory.md §6.5).
  SpectrumOptions spectrum_options = o.spectrum;
  CertifyOptions check_options = o.certify;
  if (!control) {
    spectrum_options.solve_weighted = false;
    check_options.enclosures.tight_weighted = false;
    check_options.enclosures.tight_norm = false;
  }
  a.spectrum = ComputeSpectrum(f, spectrum_options);
  if (o.check && !o.certificate) {
    progress("check (exact rigidity, interval enclosures)");
    a.check = CertifyCheck(f, a.spectrum, check_options);
  }
  if (!control) return a;

  // The start design and simulation use: the certificate's (p0 or p0').
  a.start = problem.initial;
  Formation at_start = f;
  if (o.certify.normalize && !f.leader_follower() && Scale<double>(f.d, a.start) > 0) {
    a.start = NormalizedStart<double>(f.d, a.start, f.target);
    a.start_normalized = true;
    at_start.initial = a.start;
  }
  // --retarget: the estimates are for p*' (its own spectrum: B*_w scales with the target).
  const bool retarget =
      o.certify.retarget && !o.certify.normalize && !f.leader_follower() && Scale<double>(f.d, a.start) > 0;
  if (retarget) at_start.target = RetargetedTarget<double>(f.d, f.target, a.start);
  a.design = ComputeDesign(
      at_start, retarget && at_start.target != f.target ? ComputeSpectrum(at_start, spectrum_options) : a.spectrum);
  if (o.certificate) {
    progress("certificate (exact rigidity, interval enclosures)");
    a.certificate = Certify(f, a.spectrum, o.certify);
  }
  if (o.simulation) {
    progress("simulation");
    a.simulation = analysis::SimulateWithDesign(at_start, a.spectrum, *a.design, o.simulate);
  }
  return a;
}

}  // namespace bearing_cert
