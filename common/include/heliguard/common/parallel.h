// One parallel loop and one progress bar for every program and library that needs them.
#pragma once

#include <chrono>
#include <cstddef>
#include <functional>
#include <string>

namespace heliguard::common {

/// Runs work(i) for every i in [0, count) on `threads` (>= 1) worker threads, items handed out
/// in order. The calling thread runs poll() after every batch of finished items and at least
/// every `period` meanwhile (a progress bar, writing results, other ranks' messages), and once
/// more after the last item. The first exception from work() stops the hand-out and is
/// rethrown once every worker has stopped; an exception from poll() stops and joins the workers
/// before it leaves.
void ParallelFor(std::size_t count, int threads, const std::function<void(std::size_t)>& work,
                 const std::function<void()>& poll = {},
                 std::chrono::milliseconds period = std::chrono::milliseconds(200));

/// A one-line progress bar on stderr: "[####....] done/total  pct  rate unit/s  ETA", redrawn
/// at most five times a second on a terminal, otherwise once per tenth of the work.
class Progress {
 public:
  /// `label` leads the line (may be empty); `already` were done before (not in the rate).
  Progress(std::string label, long total, long already = 0, std::string unit = "items");
  /// `done` items are done now.
  void Update(long done);
  /// One more done.
  void Step() { Update(done_ + 1); }

 private:
  std::string label_, unit_;
  long total_, done_, start_done_;
  bool tty_;
  std::chrono::steady_clock::time_point start_, last_;
};

}  // namespace heliguard::common
