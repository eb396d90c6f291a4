// Shared pieces of the plain benchmark programs (bench_scale, bench_prove:
// their own main(), one markdown table on stdout): wall-clock timing, medians,
// the table's number formats and the command-line checks (a bad argument is
// one line on stderr and exit status 2).
#pragma once

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

namespace bearing_cert::bench {

using Clock = std::chrono::steady_clock;

inline double Since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

/// Wall time of one call of f, in seconds.
template <class F>
double Time(F&& f) {
  const auto t0 = Clock::now();
  f();
  return Since(t0);
}

/// The median (NaN for none).
inline double Median(std::vector<double> x) {
  if (x.empty()) return NAN;
  std::sort(x.begin(), x.end());
  const size_t k = x.size() / 2;
  return x.size() % 2 ? x[k] : 0.5 * (x[k - 1] + x[k]);
}

/// printf-formatted, "—" when not finite.
inline std::string Fmt(const char* format, double x) {
  if (!std::isfinite(x)) return "—";
  char buf[64];
  std::snprintf(buf, sizeof buf, format, x);
  return buf;
}

/// Seconds with about three significant digits (two below 10 ms).
inline std::string Secs(double s) {
  if (!std::isfinite(s)) return "—";
  return Fmt(s >= 100 ? "%.0f" : s >= 10 ? "%.1f" : s >= 1 ? "%.2f" : s >= 0.01 ? "%.3f" : "%.2g", s);
}

/// A bad command line: "PROGRAM: WHAT (see --help)" on stderr, exit status 2.
[[noreturn]] inline void Usage(const char* program, const std::string& what) {
  std::fprintf(stderr, "%s: %s (see --help)\n", program, what.c_str());
  std::exit(2);
}

/// The value of `flag` as an integer in [1, max].
inline int PositiveInt(const char* program, const std::string& s, const char* flag, long max = 100000000) {
  char* end = nullptr;
  errno = 0;
  const long v = std::strtol(s.c_str(), &end, 10);
  if (s.empty() || *end != '\0' || errno != 0 || v < 1 || v > max)
    Usage(program, std::string(flag) + " expects a positive integer, got '" + s + "'");
  return static_cast<int>(v);
}

/// "--sizes N1,N2,...": agent counts, each at least `min_size`.
inline std::vector<int> ParseSizes(const char* program, const std::string& list, int min_size) {
  std::vector<int> sizes;
  std::stringstream ss(list);
  std::string item;
  while (std::getline(ss, item, ',')) {
    const int n = PositiveInt(program, item, "--sizes");
    if (n < min_size) Usage(program, "--sizes: each size must be at least " + std::to_string(min_size));
    sizes.push_back(n);
  }
  if (sizes.empty()) Usage(program, "--sizes expects a comma-separated list of agent counts");
  return sizes;
}

}  // namespace bearing_cert::bench
