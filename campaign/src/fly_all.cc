// The campaign's parallel loop and progress bar.
#include <heliguard/campaign/fly_all.h>

#include <atomic>
#include <condition_variable>
#include <cstdio>
#include <deque>
#include <mutex>
#include <stdexcept>
#include <thread>
#include <unistd.h>

namespace heliguard::campaign {

void FlyAll(const CampaignParams& params, const std::vector<long>& indices, int threads, const RowSink& sink,
            const RemoteRows& remote) {
  if (threads < 1) throw std::invalid_argument("FlyAll: threads = " + std::to_string(threads) + " must be >= 1");
  std::mutex mutex;
  std::condition_variable ready;
  std::deque<std::string> finished;
  std::string failure;
  std::atomic<std::size_t> next{0};
  std::atomic<bool> stop{false};
  int running = threads;
  std::vector<std::thread> pool;
  for (int t = 0; t < threads; ++t) {
    pool.emplace_back([&] {
      while (!stop) {
        const std::size_t j = next++;
        if (j >= indices.size()) break;
        std::string row;
        try {
          row = FormatRow(Fly(MakeEncounter(params, indices[j])));
        } catch (const std::exception& e) {
          std::lock_guard<std::mutex> lock(mutex);
          if (failure.empty()) failure = "encounter " + std::to_string(indices[j]) + ": " + e.what();
          stop = true;
          break;
        }
        std::lock_guard<std::mutex> lock(mutex);
        finished.push_back(std::move(row));
        ready.notify_one();
      }
      std::lock_guard<std::mutex> lock(mutex);
      --running;
      ready.notify_one();
    });
  }
  // A failing sink (a full disk) stops the workers before the error leaves.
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
  bool remote_done = !remote;
  for (;;) {
    std::deque<std::string> batch;
    bool local_done = false;
    {
      std::unique_lock<std::mutex> lock(mutex);
      ready.wait_for(lock, std::chrono::milliseconds(remote ? 5 : 200), [&] { return !finished.empty() || running == 0; });
      batch.swap(finished);
      local_done = running == 0 && finished.empty();
    }
    for (const std::string& row : batch) sink(row);
    if (!remote_done) remote_done = remote(sink);
    if (local_done && remote_done) break;
  }
  for (std::thread& t : pool) t.join();
  std::lock_guard<std::mutex> lock(mutex);
  if (!failure.empty()) throw std::runtime_error(failure);
}

Progress::Progress(long total, long already) : total_(total), done_(already), start_done_(already) {
  tty_ = isatty(STDERR_FILENO) != 0;
  start_ = last_ = std::chrono::steady_clock::now();
}

void Progress::Step() {
  ++done_;
  const auto now = std::chrono::steady_clock::now();
  const bool milestone = total_ > 0 && (done_ * 10 / total_) != ((done_ - 1) * 10 / total_);
  if (done_ != total_ && (tty_ ? now - last_ < std::chrono::milliseconds(200) : !milestone)) return;
  last_ = now;
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const double rate = elapsed > 0.0 ? static_cast<double>(done_ - start_done_) / elapsed : 0.0;
  const double eta = rate > 0.0 ? static_cast<double>(total_ - done_) / rate : 0.0;
  const int width = 30;
  const int filled = total_ > 0 ? static_cast<int>(width * done_ / total_) : width;
  std::fprintf(stderr, "%s[%s%s] %ld/%ld %5.1f%%  %.1f encounters/s  ETA %dm%02ds%s", tty_ ? "\r" : "",
               std::string(static_cast<std::size_t>(filled), '#').c_str(),
               std::string(static_cast<std::size_t>(width - filled), '.').c_str(), done_, total_,
               total_ > 0 ? 100.0 * static_cast<double>(done_) / static_cast<double>(total_) : 100.0, rate,
               static_cast<int>(eta) / 60, static_cast<int>(eta) % 60, tty_ && done_ != total_ ? "" : "\n");
  std::fflush(stderr);
}

}  // namespace heliguard::campaign
