// Small numerical helpers of the analysis stage: log-domain norms, a least
// squares line, deterministic seeds (JSON output: analysis/json_contract.h).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <optional>
#include <limits>
#include <string>

#include <Eigen/Dense>
#include <nlohmann/json.hpp>

#include "lib/format.h"

namespace bearing_cert::analysis::internal {

constexpr double kNegInf = -std::numeric_limits<double>::infinity();

/// ln‖x‖₂ without overflow or underflow (−inf for x = 0).
inline double LogNorm(const double* x, Eigen::Index len) {
  double mx = 0;
  for (Eigen::Index q = 0; q < len; ++q) mx = std::max(mx, std::abs(x[q]));
  if (mx == 0) return kNegInf;
  if (!std::isfinite(mx)) return std::numeric_limits<double>::infinity();
  double sum = 0;
  for (Eigen::Index q = 0; q < len; ++q) {
    const double y = x[q] / mx;
    sum += y * y;
  }
  return std::log(mx) + 0.5 * std::log(sum);
}
inline double LogNorm(const Eigen::VectorXd& x) { return LogNorm(x.data(), x.size()); }

/// exp that saturates to +inf instead of being undefined.
inline double SafeExp(double x) { return x > 709.78 ? std::numeric_limits<double>::infinity() : std::exp(x); }

/// Online least-squares fit y ≈ c0 + slope·x.
struct LineFit {
  long count = 0;
  double sx = 0, sy = 0, sxx = 0, sxy = 0, syy = 0;
  double x_min = 0, x_max = 0;
  void Add(double x, double y) {
    if (!std::isfinite(x) || !std::isfinite(y)) return;
    if (count == 0) x_min = x_max = x;
    x_min = std::min(x_min, x);
    x_max = std::max(x_max, x);
    ++count;
    sx += x;
    sy += y;
    sxx += x * x;
    sxy += x * y;
    syy += y * y;
  }
  bool ok() const { return count >= 3 && x_max > x_min; }
  double slope() const {
    const double nn = static_cast<double>(count);
    const double vx = sxx - sx * sx / nn;
    return (sxy - sx * sy / nn) / vx;
  }
};

/// SplitMix64: decorrelated per-sample seeds from one campaign seed.
inline std::uint64_t SplitMix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

/// Short decimal for reports: FormatNumber with `prec` significant digits.
inline std::string Fmt(double x, int prec = 4) { return FormatNumber(x, prec); }

/// e^{lx} as a decimal even when it under- or overflows a double ("1.2e-450").
inline std::string FmtLog(double lx, int prec = 4) {
  if (std::isinf(lx)) return lx > 0 ? FormatNumber(lx) : "0";
  const double l10 = lx / std::log(10.0);
  if (l10 > -300 && l10 < 300) return Fmt(std::exp(lx), prec);
  const double e = std::floor(l10);
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*fe%+.0f", prec - 1, std::pow(10.0, l10 - e), e);
  return buf;
}

}  // namespace bearing_cert::analysis::internal
