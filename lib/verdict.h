// The tri-state verdict every claim of bearing-cert carries.
#pragma once

#include <string>

namespace bearing_cert {

/// verified: proven for the exact input; refuted: proven false;
/// inconclusive: neither could be proven (a floating-point estimate alone is
/// always inconclusive).
enum class Verdict { kVerified, kRefuted, kInconclusive };

inline const char* ToString(Verdict v) {
  switch (v) {
    case Verdict::kVerified: return "verified";
    case Verdict::kRefuted: return "refuted";
    case Verdict::kInconclusive: return "inconclusive";
  }
  return "inconclusive";
}

inline bool FromString(const std::string& s, Verdict* v) {
  if (s == "verified") {
    *v = Verdict::kVerified;
    return true;
  }
  if (s == "refuted") {
    *v = Verdict::kRefuted;
    return true;
  }
  if (s == "inconclusive") {
    *v = Verdict::kInconclusive;
    return true;
  }
  return false;
}

/// Conjunction of verdicts: refuted dominates, then inconclusive.
inline Verdict And(Verdict x, Verdict y) {
  if (x == Verdict::kRefuted || y == Verdict::kRefuted) return Verdict::kRefuted;
  if (x == Verdict::kInconclusive || y == Verdict::kInconclusive) return Verdict::kInconclusive;
  return Verdict::kVerified;
}

}  // namespace bearing_cert
