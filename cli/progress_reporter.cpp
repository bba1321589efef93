#include "cli/progress_reporter.h"

#include <unistd.h>

#include <atomic>
#include <cmath>
#include <cstdio>

namespace dribble {

namespace {

// Written by the signal handler, read by the worker threads: a lock-free
// atomic is both async-signal-safe ([support.signal]) and race-free, which a
// plain volatile sig_atomic_t is not across threads.
std::atomic<int> g_interrupted{0};
static_assert(std::atomic<int>::is_always_lock_free, "the SIGINT flag must be lock-free");

// Holds the signal number (SIGINT, SIGTERM) of the first stop request, 0
// while none.
extern "C" void OnStopSignal(int signal) {
  int none = 0;
  g_interrupted.compare_exchange_strong(none, signal, std::memory_order_relaxed);
}

constexpr double kTerminalInterval = 0.2;  // s: at most five redraws a second

}  // namespace

bool StderrIsTerminal() { return isatty(fileno(stderr)) == 1; }

std::string FormatEta(double seconds) {
  if (!std::isfinite(seconds)) return "--:--";
  const long s = std::lround(std::max(0.0, seconds));
  char text[32];
  std::snprintf(text, sizeof text, "%02ld:%02ld", s / 60, s % 60);
  return text;
}

ProgressReporter::ProgressReporter(std::ostream& out, std::string stage, long total, bool terminal,
                                   long every)
    : out_(out),
      stage_(std::move(stage)),
      total_(total),
      every_(every > 0 ? every : 50),
      terminal_(terminal),
      start_(std::chrono::steady_clock::now()) {}

double ProgressReporter::Elapsed() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

std::string ProgressReporter::Line(const std::string& stage, long done, long total,
                                   double elapsed_s, const std::string& note, bool finished) {
  const double rate = elapsed_s > 0.0 ? done / elapsed_s : NAN;
  char rate_text[32];
  if (std::isfinite(rate)) {
    std::snprintf(rate_text, sizeof rate_text, "%.3g/s", rate);
  } else {
    std::snprintf(rate_text, sizeof rate_text, "-/s");
  }
  std::string line = stage + ": " + std::to_string(done);
  if (total > 0) {
    const double eta =
        done >= total ? 0.0 : (rate > 0.0 && std::isfinite(rate) ? (total - done) / rate : NAN);
    line += "/" + std::to_string(total) + " (" + rate_text + ", " +
            (finished ? std::string("done") : "ETA " + FormatEta(eta)) + ")";
  } else {
    line += std::string(" (") + rate_text + ")";
  }
  if (!note.empty()) line += " " + note;
  return line;
}

void ProgressReporter::Update(long done, const std::string& note) {
  UpdateAt(done, Elapsed(), note);
}

void ProgressReporter::UpdateAt(long done, double elapsed_s, const std::string& note) {
  const std::lock_guard<std::mutex> lock(mutex_);
  done_ = done;
  note_ = note;
  if (terminal_) {
    if (last_print_time_ >= 0.0 && elapsed_s - last_print_time_ < kTerminalInterval) return;
    out_ << "\r" << Line(stage_, done, total_, elapsed_s, note) << "\x1b[K" << std::flush;
    last_print_time_ = elapsed_s;
    last_printed_ = done;
    return;
  }
  // Milestones: tenths of a known total, multiples of every_ otherwise.
  const long milestone = total_ > 0 ? done * 10 / total_ : done / every_;
  if (milestone <= last_milestone_) return;
  last_milestone_ = milestone;
  last_printed_ = done;
  out_ << Line(stage_, done, total_, elapsed_s, note) << "\n" << std::flush;
}

void ProgressReporter::Finish(const std::string& note, bool completed) {
  FinishAt(Elapsed(), note, completed);
}

void ProgressReporter::FinishAt(double elapsed_s, const std::string& note, bool completed) {
  const std::lock_guard<std::mutex> lock(mutex_);
  if (finished_) return;
  finished_ = true;
  const std::string& text = note.empty() ? note_ : note;
  if (terminal_) {
    out_ << "\r" << Line(stage_, done_, total_, elapsed_s, text, completed) << "\x1b[K\n"
         << std::flush;
    return;
  }
  if (last_printed_ == done_ && note.empty()) return;
  out_ << Line(stage_, done_, total_, elapsed_s, text, completed) << "\n" << std::flush;
}

InterruptScope::InterruptScope() {
  ClearInterrupt();
  struct sigaction action {};
  action.sa_handler = &OnStopSignal;
  sigemptyset(&action.sa_mask);
  // One-shot: the handler resets to SIG_DFL, so a second signal kills.
  action.sa_flags = SA_RESETHAND;
  installed_int_ = sigaction(SIGINT, &action, &previous_int_) == 0;
  installed_term_ = sigaction(SIGTERM, &action, &previous_term_) == 0;
}

InterruptScope::~InterruptScope() {
  if (installed_int_) sigaction(SIGINT, &previous_int_, nullptr);
  if (installed_term_) sigaction(SIGTERM, &previous_term_, nullptr);
}

bool InterruptRequested() { return g_interrupted.load(std::memory_order_relaxed) != 0; }
int InterruptExitCode() {
  const int signal = g_interrupted.load(std::memory_order_relaxed);
  return 128 + (signal != 0 ? signal : SIGINT);
}
void RequestInterrupt(int signal) { OnStopSignal(signal); }
void ClearInterrupt() { g_interrupted.store(0, std::memory_order_relaxed); }

}  // namespace dribble
