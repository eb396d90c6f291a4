// Interval arithmetic for certificates: Boost.Interval with the default
// (save_state<rounded_arith_opp<double>>) rounding, sqrt hardened, usable as an Eigen scalar.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include <boost/numeric/interval.hpp>
#include <boost/numeric/interval/compare/explicit.hpp>
#include <Eigen/Core>

#include "lib/types.h"

namespace bearing_cert {

namespace internal {

/// The default rounding policy save_state<rounded_arith_opp<double>>, except
/// for sqrt. rounded_arith_opp evaluates sqrt_down and sqrt_up as the same
/// expression sqrt(x) under two rounding modes, and GCC (even with
/// -frounding-math) merges them when it can prove both operands equal, e.g.
/// sqrt(Interval(2.0)) gave [s, s] with s rounded down: an enclosure that
/// misses sqrt(2) (tests/verify/interval_test.cc). Here each end is one sqrt
/// in whatever mode is current, widened by one ulp outward: a result rounded
/// in any mode is within one ulp of the exact root, so this is sound even if
/// the two evaluations are merged.
struct SafeSqrtRounding : boost::numeric::interval_lib::rounded_arith_opp<double> {
  double sqrt_down(const double& x) { return std::nextafter(std::sqrt(x), -std::numeric_limits<double>::infinity()); }
  double sqrt_up(const double& x) { return std::nextafter(std::sqrt(x), std::numeric_limits<double>::infinity()); }
};

}  // namespace internal

/// Outward-rounded interval. Only the default rounding policy (opposite
/// trick, saved rounding state) is sound, and only with -frounding-math
/// (libraries.md); interval_selftest.h checks it. sqrt is made immune to
/// merged evaluations, see internal::SafeSqrtRounding.
using Interval = boost::numeric::interval<
    double, boost::numeric::interval_lib::policies<boost::numeric::interval_lib::save_state<internal::SafeSqrtRounding>,
                                                   boost::numeric::interval_lib::checking_strict<double>>>;

}  // namespace bearing_cert

namespace bearing_cert {

/// Interval with the rounding mode left alone: Boost.Interval's documented
/// "unprotected" form of Interval. Every operation assumes the mode that
/// IntervalRoundingScope sets (upward, for the opposite trick), so each one
/// costs no fesetround; outside such a scope its results are wrong. The same
/// operations in the same order give bit-identical enclosures to Interval's
/// (tests/verify/inertia_test.cc).
using FastInterval = boost::numeric::interval_lib::unprotect<Interval>::type;
/// Sets the rounding mode FastInterval needs for its lifetime and restores
/// the caller's on exit (Boost.Interval's save_state rounding object).
using IntervalRoundingScope = Interval::traits_type::rounding;

}  // namespace bearing_cert

namespace Eigen {
// Interval and FastInterval as Eigen scalars.
template <class Policies>
struct NumTraits<boost::numeric::interval<double, Policies>>
    : GenericNumTraits<boost::numeric::interval<double, Policies>> {
  using Real = boost::numeric::interval<double, Policies>;
  using NonInteger = Real;
  using Nested = Real;
  using Literal = double;
  enum {
    IsComplex = 0,
    IsInteger = 0,
    IsSigned = 1,
    RequireInitialization = 1,
    ReadCost = 2,
    AddCost = 8,
    MulCost = 16
  };
  static inline Real epsilon() { return Real(std::numeric_limits<double>::epsilon()); }
  static inline Real dummy_precision() { return Real(1e-12); }
  static inline int digits10() { return 15; }
};
}  // namespace Eigen

namespace bearing_cert {

using IVec = Vec<Interval>;
using IMat = Mat<Interval>;

inline double Lo(const Interval& x) { return x.lower(); }
inline double Hi(const Interval& x) { return x.upper(); }
/// Certainly x < y for every point of both intervals.
inline bool CertLess(const Interval& x, const Interval& y) { return x.upper() < y.lower(); }
/// Certainly x ≤ y.
inline bool CertLessEq(const Interval& x, const Interval& y) { return x.upper() <= y.lower(); }
/// Possibly x < y.
inline bool PossLess(const Interval& x, const Interval& y) { return x.lower() < y.upper(); }

/// Encloses a vector of exact doubles.
inline IVec ToInterval(const VecX& x) {
  IVec out(x.size());
  for (Eigen::Index i = 0; i < x.size(); ++i) out[i] = Interval(x[i]);
  return out;
}

/// The same enclosure as an Interval (no arithmetic).
inline Interval Protect(const FastInterval& x) { return Interval(x.lower(), x.upper()); }
/// The radius of x about a float m (any float: a midpoint, rounded as it
/// came), rounded up: m − lo in round to nearest can fall below the true
/// radius. I is Interval, or FastInterval inside an IntervalRoundingScope.
template <class I>
double RadiusAbout(const I& x, double m) {
  return std::max((I(m) - I(x.lower())).upper(), (I(x.upper()) - I(m)).upper());
}
/// The same enclosure as a FastInterval (no arithmetic).
inline FastInterval Unprotect(const Interval& x) { return FastInterval(x.lower(), x.upper()); }

/// Midpoints (rounded to nearest) of an interval vector.
inline VecX Mid(const IVec& x) {
  VecX out(x.size());
  for (Eigen::Index i = 0; i < x.size(); ++i) out[i] = boost::numeric::median(x[i]);
  return out;
}

/// x printed with 10 significant digits, rounded down (up = false) or up, so
/// that the printed decimal is itself a bound: printed ≤ x (≥ x when up).
/// Infinite bounds print as "-inf"/"inf"; NaN (never a valid bound) as "n/a".
std::string FormatDirected(double x, bool up);

/// "[lower, upper]" with each end printed outward (FormatDirected): the printed
/// interval contains the interval, hence the exact value it encloses.
std::string FormatInterval(const Interval& x);

/// A floating-point estimate moved into the enclosure of the value it
/// estimates (the exact value lies inside, so this only removes rounding
/// noise); non-finite estimates are returned unchanged.
inline double ClampToEnclosure(double estimate, const Interval& enc) {
  return std::isfinite(estimate) ? std::min(std::max(estimate, enc.lower()), enc.upper()) : estimate;
}

/// Relative width (hi − lo)/|mid|, +inf for an interval containing 0 and wider than 0.
double RelativeWidth(const Interval& x);

namespace internal {

// Rigorous elementary functions and the predicates that lib/'s templates
// (lib/conditions.h) call unqualified: declared in the namespace of
// Interval's rounding policy, so argument-dependent lookup finds them when a
// template is instantiated with Interval (non-templates, so they win over
// Boost's own exp/log, which need a transcendental rounding policy).

/// Encloses {e^x : x ∈ X}: each end in 50-digit arithmetic, widened outward
/// by two ulps (verify/transcendental.cc).
Interval exp(const Interval& x);
/// Encloses {ln x : x ∈ X ∩ (0, ∞)}; the lower end is −inf when X reaches 0
/// (and the whole line when X has no positive point).
Interval log(const Interval& x);
/// Encloses {x^p : x ∈ X, p ∈ P} for X ≥ 0 (x^p = e^{p ln x}, 0^p = 0 for p > 0);
/// [0, +inf] when X has negative points or P is not certainly positive at x = 0.
Interval pow(const Interval& x, const Interval& p);

/// Certainly x > 0 (every point).
inline bool CertainlyPositive(const Interval& x) { return x.lower() > 0; }
/// Certainly x ≥ y.
inline bool CertainlyAtLeast(const Interval& x, const Interval& y) { return x.lower() >= y.upper(); }
/// Encloses max(x, y) for x ∈ X, y ∈ Y.
inline Interval Larger(const Interval& x, const Interval& y) {
  return Interval(std::max(x.lower(), y.lower()), std::max(x.upper(), y.upper()));
}

}  // namespace internal

}  // namespace bearing_cert
