// Progress on stderr for the CLI: shown only when stderr is a terminal and
// --quiet is not given, only for a phase that has lasted a second, with the
// elapsed time, and with the rate and the time left when the phase counts its
// work. stdout stays the result: `bearing-cert campaign F > out.txt` still
// shows the progress on the terminal and writes nothing else to out.txt.
#pragma once

#include <chrono>
#include <condition_variable>
#include <functional>
#include <mutex>
#include <string>
#include <thread>

namespace bearing_cert::apps {

class ProgressLine {
 public:
  /// `enabled` false: every call does nothing (a file, a pipe, --quiet).
  ProgressLine(std::string command, bool enabled);
  ~ProgressLine();
  ProgressLine(const ProgressLine&) = delete;
  ProgressLine& operator=(const ProgressLine&) = delete;

  /// Starts a phase (ends the previous one).
  void Phase(const std::string& what);
  /// Work done in the current phase, for the rate and the time left.
  void Count(long done, long total, const char* unit);
  /// Ends the current phase and clears the line.
  void Done();

  /// Phase() as a callback, for the library's progress hooks (empty when disabled).
  std::function<void(const std::string&)> PhaseCallback();

  /// True when stderr is a terminal and `quiet` is false.
  static bool Wanted(bool quiet);

 private:
  void Loop();
  void Draw(bool force);  // with mu_ held

  std::string command_;
  bool enabled_ = false;
  std::mutex mu_;
  std::condition_variable cv_;
  bool stop_ = false, shown_ = false;
  std::string phase_;
  const char* unit_ = "";
  long done_ = 0, total_ = 0;
  double after_ = 1.0;  ///< seconds a phase runs before it is shown
  std::chrono::steady_clock::time_point start_;
  std::thread thread_;
};

}  // namespace bearing_cert::apps
