#include "apps/progress.h"

#include <unistd.h>

#include <cstdio>
#include <cstdlib>

namespace bearing_cert::apps {

bool ProgressLine::Wanted(bool quiet) { return !quiet && ::isatty(STDERR_FILENO) != 0; }

ProgressLine::ProgressLine(std::string command, bool enabled) : command_(std::move(command)), enabled_(enabled) {
  // BC_PROGRESS_AFTER=SECONDS changes the one-second threshold (the tests use 0).
  if (const char* env = std::getenv("BC_PROGRESS_AFTER")) {
    char* end = nullptr;
    const double v = std::strtod(env, &end);
    if (end != env && v >= 0 && v < 1e6) after_ = v;
  }
  if (enabled_) thread_ = std::thread([this] { Loop(); });
}

ProgressLine::~ProgressLine() {
  if (!enabled_) return;
  {
    std::lock_guard<std::mutex> lock(mu_);
    stop_ = true;
  }
  cv_.notify_all();
  thread_.join();
  Done();
}

void ProgressLine::Phase(const std::string& what) {
  if (!enabled_) return;
  std::lock_guard<std::mutex> lock(mu_);
  if (shown_) std::fputs("\r\033[K", stderr);
  shown_ = false;
  phase_ = what;
  done_ = total_ = 0;
  unit_ = "";
  start_ = std::chrono::steady_clock::now();
  if (after_ <= 0) Draw(true);  // BC_PROGRESS_AFTER=0: every phase at once (the tests)
}

void ProgressLine::Count(long done, long total, const char* unit) {
  if (!enabled_) return;
  std::lock_guard<std::mutex> lock(mu_);
  done_ = done;
  total_ = total;
  unit_ = unit;
}

void ProgressLine::Done() {
  if (!enabled_) return;
  std::lock_guard<std::mutex> lock(mu_);
  if (shown_) std::fputs("\r\033[K", stderr);
  std::fflush(stderr);
  shown_ = false;
  phase_.clear();
}

std::function<void(const std::string&)> ProgressLine::PhaseCallback() {
  if (!enabled_) return {};
  return [this](const std::string& what) { Phase(what); };
}

void ProgressLine::Draw(bool force) {
  if (phase_.empty()) return;
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  if (!force && secs < after_) return;  // only phases that last
  char tail[160] = "";
  if (total_ > 0 && done_ > 0) {
    const double rate = done_ / secs;
    const double left = (total_ - done_) / rate;
    std::snprintf(tail, sizeof tail, "  %ld/%ld %s, %.1f %s/s, about %.0f s left", done_, total_, unit_, rate, unit_,
                  left);
  }
  std::fprintf(stderr, "\r\033[Kbearing-cert %s: %s ... %.0f s%s", command_.c_str(), phase_.c_str(), secs, tail);
  std::fflush(stderr);
  shown_ = true;
}

void ProgressLine::Loop() {
  std::unique_lock<std::mutex> lock(mu_);
  while (!stop_) {
    cv_.wait_for(lock, std::chrono::milliseconds(250));
    if (!stop_) Draw(false);
  }
}

}  // namespace bearing_cert::apps
