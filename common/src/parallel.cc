// The parallel loop and the progress bar.
#include <heliguard/common/parallel.h>

#include <atomic>
#include <condition_variable>
#include <cstdio>
#include <exception>
#include <mutex>
#include <stdexcept>
#include <thread>
#include <unistd.h>
#include <vector>

namespace heliguard::common {

void ParallelFor(std::size_t count, int threads, const std::function<void(std::size_t)>& work,
                 const std::function<void()>& poll, std::chrono::milliseconds period) {
  if (threads < 1) throw std::invalid_argument("ParallelFor: threads = " + std::to_string(threads) + " must be >= 1");
  std::mutex mutex;
  std::condition_variable wake;
  std::exception_ptr failure;
  std::atomic<std::size_t> next{0};
  std::atomic<bool> stop{false};
  long finished = 0;  // items done since the caller last looked, under `mutex`
  int running = threads;
  std::vector<std::thread> pool;
  // Whatever leaves this function, the workers are stopped and joined first.
  struct Joiner {
    std::vector<std::thread>& pool;
    std::atomic<bool>& stop;
    ~Joiner() {
      stop = true;
      for (std::thread& t : pool) {
        if (t.joinable()) t.join();
      }
    }
  } joiner{pool, stop};
  for (int t = 0; t < threads; ++t) {
    pool.emplace_back([&] {
      while (!stop) {
        const std::size_t i = next++;
        if (i >= count) break;
        try {
          work(i);
        } catch (...) {
          std::lock_guard<std::mutex> lock(mutex);
          if (!failure) failure = std::current_exception();
          stop = true;
          break;
        }
        std::lock_guard<std::mutex> lock(mutex);
        ++finished;
        wake.notify_one();
      }
      std::lock_guard<std::mutex> lock(mutex);
      --running;
      wake.notify_one();
    });
  }
  for (bool last = false; !last;) {
    {
      std::unique_lock<std::mutex> lock(mutex);
      wake.wait_for(lock, period, [&] { return finished > 0 || running == 0; });
      finished = 0;
      last = running == 0;
    }
    if (poll) poll();
  }
  for (std::thread& t : pool) t.join();
  if (failure) std::rethrow_exception(failure);
}

Progress::Progress(std::string label, long total, long already, std::string unit)
    : label_(std::move(label)), unit_(std::move(unit)), total_(total), done_(already), start_done_(already) {
  tty_ = isatty(STDERR_FILENO) != 0;
  start_ = last_ = std::chrono::steady_clock::now();
}

void Progress::Update(long done) {
  const long before = done_;
  done_ = done;
  if (done_ == before) return;
  const auto now = std::chrono::steady_clock::now();
  const bool milestone = total_ > 0 && (done_ * 10 / total_) != (before * 10 / total_);
  if (done_ != total_ && (tty_ ? now - last_ < std::chrono::milliseconds(200) : !milestone)) return;
  last_ = now;
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const double rate = elapsed > 0.0 ? static_cast<double>(done_ - start_done_) / elapsed : 0.0;
  const double eta = rate > 0.0 ? static_cast<double>(total_ - done_) / rate : 0.0;
  const int width = 30;
  const int filled = total_ > 0 ? static_cast<int>(width * done_ / total_) : width;
  std::fprintf(stderr, "%s%s%s[%s%s] %ld/%ld %5.1f%%  %.1f %s/s  ETA %dm%02ds%s", tty_ ? "\r" : "", label_.c_str(),
               label_.empty() ? "" : " ", std::string(static_cast<std::size_t>(filled), '#').c_str(),
               std::string(static_cast<std::size_t>(width - filled), '.').c_str(), done_, total_,
               total_ > 0 ? 100.0 * static_cast<double>(done_) / static_cast<double>(total_) : 100.0, rate,
               unit_.c_str(), static_cast<int>(eta) / 60, static_cast<int>(eta) % 60,
               tty_ && done_ != total_ ? "" : "\n");
  std::fflush(stderr);
}

}  // namespace heliguard::common
