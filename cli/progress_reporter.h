#pragma once
/// Progress of long commands (optimize, sweep) on stderr, and their Ctrl-C.
///
/// ProgressReporter prints `stage: done/total (rate/s, ETA mm:ss)` (or
/// `stage: done (rate/s)` when the total is unknown). On a terminal the line
/// overwrites itself, at most five times a second; otherwise (a log, a pipe)
/// one line per milestone: every 10 % of a known total, every `every` steps of
/// an unknown one, and a final line.
///
/// InterruptScope installs a SIGINT and a SIGTERM handler that only raise a
/// flag; the optimiser and the sweep check it between evaluations and stop
/// in order (every finished evaluation stored), with exit code 128 + the
/// signal: 130 for Ctrl-C, 143 for SIGTERM. A second signal gets the default
/// action (the handler is one-shot, SA_RESETHAND).
#include <chrono>
#include <csignal>
#include <mutex>
#include <ostream>
#include <string>

namespace dribble {

/// Exit code of a command stopped by Ctrl-C (128 + SIGINT, as the shells
/// report it); SIGTERM gives 143 (InterruptExitCode).
inline constexpr int kExitInterrupted = 130;

/// Whether stderr is a terminal (isatty).
bool StderrIsTerminal();

/// "mm:ss" of a non-negative duration in seconds (minutes may exceed 59;
/// "--:--" for NaN or infinity).
std::string FormatEta(double seconds);

class ProgressReporter {
 public:
  /// total <= 0: unknown. every: milestone spacing for an unknown total.
  ProgressReporter(std::ostream& out, std::string stage, long total, bool terminal,
                   long every = 50);
  ProgressReporter(const ProgressReporter&) = delete;
  ProgressReporter& operator=(const ProgressReporter&) = delete;

  /// `done` steps are complete; `note` is appended to the line. Thread-safe.
  void Update(long done, const std::string& note = "");
  /// The same with the elapsed time given (tests, replays).
  void UpdateAt(long done, double elapsed_s, const std::string& note = "");
  /// The final line (and the newline ending a terminal's self-overwriting
  /// line); "done" in place of the ETA unless the stage did not complete.
  void Finish(const std::string& note = "", bool completed = true);
  void FinishAt(double elapsed_s, const std::string& note = "", bool completed = true);

  /// The line for `done` steps after `elapsed_s` seconds, without newline;
  /// a finished stage shows "done" in place of the ETA.
  static std::string Line(const std::string& stage, long done, long total, double elapsed_s,
                          const std::string& note = "", bool finished = false);

 private:
  double Elapsed() const;

  std::ostream& out_;
  std::string stage_;
  long total_, every_;
  bool terminal_;
  std::chrono::steady_clock::time_point start_;
  std::mutex mutex_;
  long done_ = 0;
  std::string note_;
  long last_printed_ = -1;   ///< done at the last printed line
  long last_milestone_ = 0;  ///< milestone index at the last printed line
  double last_print_time_ = -1.0;
  bool finished_ = false;
};

/// Installs the SIGINT and SIGTERM handlers for its lifetime (and clears
/// the flag); the previous handlers are restored on destruction.
class InterruptScope {
 public:
  InterruptScope();
  ~InterruptScope();
  InterruptScope(const InterruptScope&) = delete;
  InterruptScope& operator=(const InterruptScope&) = delete;

 private:
  struct sigaction previous_int_ {};
  struct sigaction previous_term_ {};
  bool installed_int_ = false;
  bool installed_term_ = false;
};

/// Whether Ctrl-C or SIGTERM came (or RequestInterrupt was called) since the
/// scope began.
bool InterruptRequested();
/// 128 + the signal that asked to stop first (130 when none did).
int InterruptExitCode();
/// What the handler does for `signal`; tests call it instead of sending one.
void RequestInterrupt(int signal = SIGINT);
void ClearInterrupt();

}  // namespace dribble
