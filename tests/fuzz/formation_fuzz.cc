// libFuzzer target for the formation-file parser and, on small valid
// formations, for the check/design/certify path behind it; every input is also
// a robot profile for ParseRobotProfile (lib/robot_profile.h).
//
// Any input must either parse or throw InputError; a parsed formation must
// round-trip through FormationToJson. A parsed formation with n <= 12 agents,
// m <= 66 edges and dn <= 48 then goes through what `check`, `design` and
// `certify` run (ComputeSpectrum, CertifyCheck, ComputeDesign, Certify and the
// JSON/text renderers), with the spectrum path and --normalize chosen by the
// input's size. Only InputError (missing gains, gamma or initial) may
// escape them: any other exception, a crash, a sanitizer report or a failed
// consistency check below is a bug (the CLI's exit 4 or worse). Keep the input
// as a test in tests/bad_inputs/ (or tests/bad_inputs/hostile/ when valid).
//
// Every input is also a YAML formation file (ParseFormationYaml): it must parse
// or throw InputError, in one line; a parsed formation must round-trip through
// FormationToJson as the JSON one does, and when the input is also valid JSON
// both must give the same formation (JSON is YAML 1.2 flow style). A YAML
// input found here belongs in tests/bad_inputs/yaml/.
//
// As a profile, any input must either parse or throw InputError, and a parsed
// profile must keep the promises of RobotProfile (every number finite, each
// field within its rule) and give finite values to what lib/hardware.h and the
// hardware command compute from it (sample period, delay, wheel factor); a bad
// profile found here belongs in tests/bad_inputs/profiles/.
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "lib/design.h"
#include "lib/errors.h"
#include "lib/formation_io.h"
#include "lib/hardware.h"
#include "lib/robot_profile.h"
#include "lib/spectrum.h"
#include "reports/render.h"
#include "verify/certify.h"

namespace bc = bearing_cert;

namespace {

[[noreturn]] void Defect(const char* what) {
  std::fprintf(stderr, "formation_fuzz: %s\n", what);
  std::abort();
}

// "nan" as a word, any case: a NaN leaking into the text output.
bool HasNanWord(const std::string& s) {
  for (size_t k = 0; k + 3 <= s.size(); ++k) {
    if (std::tolower(static_cast<unsigned char>(s[k])) != 'n' ||
        std::tolower(static_cast<unsigned char>(s[k + 1])) != 'a' ||
        std::tolower(static_cast<unsigned char>(s[k + 2])) != 'n')
      continue;
    const bool left = k == 0 || !std::isalnum(static_cast<unsigned char>(s[k - 1]));
    const bool right = k + 3 == s.size() || !std::isalnum(static_cast<unsigned char>(s[k + 3]));
    if (left && right) return true;
  }
  return false;
}

void CheckRender(const nlohmann::json& j, const std::string& text) {
  (void)j.dump(2);  // throws on a string that is not UTF-8
  if (HasNanWord(text)) Defect("NaN in the text output");
}

// The certify path, as apps/bearing_cert.cc runs it for check, design and
// certify. `variant` picks the CLI's options: --spectrum-path auto/dense/sparse
// and --normalize.
void RunStages(bc::Formation f, size_t variant) {
  f.name.clear();  // the text renders are searched for "nan"
  bc::SpectrumOptions so;
  so.path = variant % 3 == 0   ? bc::SpectrumOptions::Path::kAuto
            : variant % 3 == 1 ? bc::SpectrumOptions::Path::kDense
                               : bc::SpectrumOptions::Path::kSparse;
  bc::CertifyOptions co;
  co.normalize = (variant / 3) % 2 == 1;
  const bc::SpectrumResult s = bc::ComputeSpectrum(f, so);
  const bc::CheckCertificate check = bc::CertifyCheck(f, s);
  CheckRender(bc::CheckJson(f, s, check), bc::CheckText(f, s, check));

  // Soundness cross-check of two independent proofs: an exact flex (rank
  // deficiency) means λ_{d+2}(B*) = 0, so its certified lower bound must be <= 0;
  // a verified rank means λ_{d+2}(B*) > 0, so the upper bound must be > 0.
  const bc::Interval& l = check.spectrum.lambda_d2.range;
  if (check.rigidity.verdict == bc::Verdict::kRefuted && l.lower() > 0)
    Defect("rigidity refuted but lambda_d2 certified > 0");
  if (check.rigidity.verdict == bc::Verdict::kVerified && !(l.upper() > 0))
    Defect("rigidity verified but lambda_d2 certified <= 0");

  bc::DesignResult d;
  try {
    // Gains, gamma, the start, and --normalize with s(t0) = 0: input errors (exit 2).
    bc::ValidateCertifyInput(f, co);
    bc::DesignOptions dopt;
    dopt.normalize = co.normalize;
    d = bc::ComputeDesign(f, s, dopt);
  } catch (const bc::InputError&) {
    return;  // design/certify refuse the file with exit 2
  }
  const bc::CertifyResult r = bc::Certify(f, s, co);
  const int code = r.ExitCode();
  if (code != 0 && code != 1 && code != 3) Defect("certify exit status not 0, 1 or 3");
  CheckRender(bc::DesignJson(f, s, d, r), bc::DesignText(f, s, d, r));
  CheckRender(bc::CertifyJson(f, s, d, r), bc::CertifyText(f, s, d, r));
}

bool Finite(double x) { return std::isfinite(x); }

// A range [lo, hi] of the profile's gain search: 0 < lo <= hi, finite.
void CheckRange(const std::optional<bc::GainRange>& r) {
  if (r && !(Finite(r->lo) && Finite(r->hi) && r->lo > 0 && r->lo <= r->hi)) Defect("profile: bad gain range");
}

// The profile side: parse or InputError; a parsed profile keeps its promises.
void FuzzProfile(const std::string& text) {
  bc::RobotProfile p;
  try {
    p = bc::ParseRobotProfile(text, "fuzz");
  } catch (const bc::InputError&) {
    return;
  }  // any other exception escapes: a crash
  if (p.unicycle()) {
    if (!(Finite(p.look_ahead) && p.look_ahead > 0 && Finite(p.wheel_track) && p.wheel_track > 0 &&
          Finite(p.max_wheel_speed) && p.max_wheel_speed > 0 && p.max_speed == 0))
      Defect("profile: unicycle fields out of their rules");
  } else {
    if (!(Finite(p.max_speed) && p.max_speed > 0 && p.look_ahead == 0 && p.wheel_track == 0 && p.max_wheel_speed == 0))
      Defect("profile: single-integrator fields out of their rules");
  }
  if (!(Finite(p.speed_limit()) && p.speed_limit() > 0)) Defect("profile: speed limit not finite and > 0");
  if (!(Finite(p.control_rate) && p.control_rate > 0)) Defect("profile: control_rate not finite and > 0");
  if (!(Finite(p.bearing_noise) && p.bearing_noise >= 0 && p.bearing_noise < M_PI / 8))
    Defect("profile: bearing_noise outside [0, pi/8)");
  if (!(Finite(p.noise_bound) && p.noise_bound >= 0 && p.noise_bound < M_PI / 2))
    Defect("profile: noise_bound outside [0, pi/2)");
  if (!p.noise_bound_given && p.noise_bound != 4 * p.bearing_noise)
    Defect("profile: default noise_bound is not 4 sigma");
  if (!(Finite(p.latency) && p.latency >= 0)) Defect("profile: latency not finite and >= 0");
  if (!(Finite(p.T) && p.T > 0)) Defect("profile: T not finite and > 0");
  if (p.final_error && !(Finite(*p.final_error) && *p.final_error > 0)) Defect("profile: final_error not > 0");
  CheckRange(p.a_bounds);
  CheckRange(p.b_bounds);
  CheckRange(p.h_bounds);
  CheckRange(p.T_bar_bounds);
  if (p.T_bar_bounds && !(p.T_bar_bounds->hi > p.T)) Defect("profile: T_bar range allows no T_bar > T");
  // What the hardware command computes from the profile alone.
  if (!(Finite(p.sample_period()) && p.sample_period() > 0)) Defect("profile: sample period not finite and > 0");
  const int D = p.delay_samples();
  if (D < 0 || D > 1000001) Defect("profile: delay_samples out of [0, 10^6 + 1]");
  if (p.latency == 0 && D != 0) Defect("profile: no latency but a delay");
  const double q = bc::hardware::SampledGainLimit<double>(D);
  if (!(Finite(q) && q > 0)) Defect("profile: sampled-data limit not finite and > 0");
  const double w = bc::hardware::WheelFactor<double>(p);
  if (!(Finite(w) && w >= 1)) Defect("profile: wheel factor not finite and >= 1");
}

// A parsed formation survives FormationToJson and ParseFormation unchanged.
void CheckRoundTrip(const bc::Formation& f) {
  const std::string again = bc::FormationToJson(f);
  bc::Formation g;
  try {
    g = bc::ParseFormation(again, "roundtrip");
  } catch (const bc::InputError&) {
    Defect("FormationToJson wrote what ParseFormation refuses");
  }
  if (g.target != f.target || g.m() != f.m() || g.leaders != f.leaders || g.d != f.d)
    Defect("round trip changed the formation");
  if (bc::FormationToJson(g) != again) Defect("round trip changed the formation's JSON");
}

// The YAML side: parse or a one-line InputError; what parses round-trips.
std::optional<bc::Formation> FuzzYaml(const std::string& text) {
  try {
    bc::Formation f = bc::ParseFormationYaml(text, "fuzz.yaml");
    CheckRoundTrip(f);
    return f;
  } catch (const bc::InputError& e) {
    if (std::string(e.what()).find('\n') != std::string::npos) Defect("YAML error message on more than one line");
    return std::nullopt;
  }  // any other exception escapes: a crash
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  FuzzProfile(text);
  const std::optional<bc::Formation> from_yaml = FuzzYaml(text);
  bc::Formation f;
  try {
    f = bc::ParseFormation(text, "fuzz");
  } catch (const bc::InputError&) {
    return 0;
  }
  CheckRoundTrip(f);
  // Valid JSON is the same formation read as YAML (unless YAML refuses what
  // JSON allows: a key like "<<"; or its tabs as indentation, a "\/" escape).
  if (from_yaml && bc::FormationToJson(*from_yaml) != bc::FormationToJson(f))
    Defect("the same text is another formation as YAML than as JSON");

  // Small formations only, so that an execution stays in milliseconds.
  // The options derive from the input's size, so that a crash reproduces from the file alone.
  if (f.n() <= 12 && f.m() <= 66 && f.n() * f.d <= 48) RunStages(f, size);  // other exceptions escape: a crash
  return 0;
}
