/// @file
/// A fixed-rate loop for the robot PC (thesis §5.1): absolute deadlines on
/// CLOCK_MONOTONIC (`clock_nanosleep` with TIMER_ABSTIME, so a late cycle does not push the
/// ones after it), overrun counting, and the measured wake-up lateness with its p50 / p99 / max.
/// `try_realtime` asks for SCHED_FIFO and mlockall and says in one line what it got.
///
/// `wait` is noexcept and allocation-free (the lateness buffer is sized at construction; past
/// its end the statistics keep the maximum and the count, not the percentiles).
#pragma once

#include <sched.h>
#include <sys/mman.h>
#include <time.h>

#include <algorithm>
#include <cerrno>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

namespace parallax::io {

/// What `try_realtime` got: the two requests and a one-line notice for the log.
struct RealtimeReport {
  bool fifo = false;
  bool locked = false;
  std::string notice;
};

/// Asks for SCHED_FIFO at `priority` (1…99) and mlockall(MCL_CURRENT | MCL_FUTURE). Without
/// the privilege (CAP_SYS_NICE / an rtprio limit, CAP_IPC_LOCK / a memlock limit) each fails
/// and the loop runs as an ordinary thread; the notice says so.
inline RealtimeReport try_realtime(int priority = 80) {
  RealtimeReport r;
  sched_param p{};
  p.sched_priority = priority;
  const int fifo_err = sched_setscheduler(0, SCHED_FIFO, &p) == 0 ? 0 : errno;
  r.fifo = fifo_err == 0;
  const int lock_err = mlockall(MCL_CURRENT | MCL_FUTURE) == 0 ? 0 : errno;
  r.locked = lock_err == 0;
  r.notice = std::string("real time: ") +
             (r.fifo ? "SCHED_FIFO " + std::to_string(priority)
                     : std::string("SCHED_FIFO not permitted (") + std::strerror(fifo_err) +
                           "), ordinary scheduling") +
             "; " +
             (r.locked ? "memory locked"
                       : std::string("mlockall not permitted (") + std::strerror(lock_err) + ")");
  return r;
}

inline std::int64_t monotonic_ns() noexcept {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

/// Lateness statistics [µs] of the cycles that ran.
struct JitterStats {
  long cycles = 0, overruns = 0;
  double p50_us = 0, p99_us = 0, max_us = 0;
};

class PeriodicLoop {
 public:
  /// `period_ns` > 0; `keep` cycles of lateness are kept for the percentiles.
  explicit PeriodicLoop(std::int64_t period_ns, std::size_t keep = 1 << 20)
      : period_ns_(period_ns) {
    if (period_ns <= 0)
      throw std::invalid_argument("parallax::io::PeriodicLoop: period must be > 0");
    late_ns_.resize(keep);
  }

  /// Starts the schedule: the first deadline is one period from now.
  void start() noexcept {
    next_ns_ = monotonic_ns() + period_ns_;
    cycles_ = overruns_ = 0;
    max_late_ns_ = 0;
  }

  /// Sleeps until the next deadline and returns the time it woke [ns, CLOCK_MONOTONIC]. A
  /// cycle that woke more than one period late is an overrun: the schedule skips the missed
  /// deadlines (it never runs a burst of cycles to catch up) and counts them.
  std::int64_t wait() noexcept {
    timespec ts{};
    ts.tv_sec = static_cast<time_t>(next_ns_ / 1'000'000'000);
    ts.tv_nsec = static_cast<long>(next_ns_ % 1'000'000'000);
    while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
    }
    const std::int64_t now = monotonic_ns();
    aimed_ns_ = next_ns_;
    const std::int64_t late = now - next_ns_;
    if (static_cast<std::size_t>(cycles_) < late_ns_.size())
      late_ns_[static_cast<std::size_t>(cycles_)] = late;
    max_late_ns_ = std::max(max_late_ns_, late);
    ++cycles_;
    next_ns_ += period_ns_;
    if (late >= period_ns_) {
      const std::int64_t missed = late / period_ns_;
      overruns_ += missed;
      next_ns_ += missed * period_ns_;
    }
    return now;
  }

  /// The deadline the last `wait` slept to.
  std::int64_t deadline_ns() const noexcept { return aimed_ns_; }
  std::int64_t period_ns() const noexcept { return period_ns_; }
  long cycles() const noexcept { return cycles_; }
  long overruns() const noexcept { return overruns_; }

  /// The percentiles of the kept lateness samples (sorts a copy: call it after the loop).
  JitterStats stats() const {
    JitterStats s;
    s.cycles = cycles_;
    s.overruns = overruns_;
    const std::size_t n = std::min(static_cast<std::size_t>(cycles_), late_ns_.size());
    if (n == 0) return s;
    std::vector<std::int64_t> v(late_ns_.begin(),
                                late_ns_.begin() + static_cast<std::ptrdiff_t>(n));
    std::sort(v.begin(), v.end());
    s.p50_us = 1e-3 * static_cast<double>(v[n / 2]);
    s.p99_us = 1e-3 * static_cast<double>(v[std::min(n - 1, n * 99 / 100)]);
    s.max_us = 1e-3 * static_cast<double>(max_late_ns_);
    return s;
  }

 private:
  std::int64_t period_ns_;
  std::int64_t next_ns_ = 0, aimed_ns_ = 0;
  long cycles_ = 0, overruns_ = 0;
  std::int64_t max_late_ns_ = 0;
  std::vector<std::int64_t> late_ns_;
};

}  // namespace parallax::io
