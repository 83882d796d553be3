// The campaign's parallel loop: common::ParallelFor, rows handed to the caller's thread.
#include <heliguard/campaign/fly_all.h>

#include <heliguard/common/parallel.h>

#include <deque>
#include <mutex>
#include <stdexcept>
#include <thread>

namespace heliguard::campaign {

void FlyAll(const CampaignParams& params, const std::vector<long>& indices, int threads, const RowSink& sink,
            const RemoteRows& remote) {
  std::mutex mutex;
  std::deque<std::string> finished;
  bool remote_done = !remote;
  const auto drain = [&] {
    std::deque<std::string> batch;
    {
      std::lock_guard<std::mutex> lock(mutex);
      batch.swap(finished);
    }
    for (const std::string& row : batch) sink(row);
    if (!remote_done) remote_done = remote(sink);
  };
  common::ParallelFor(
      indices.size(), threads,
      [&](std::size_t j) {
        std::string row;
        try {
          row = FormatRow(Fly(MakeEncounter(params, indices[j])));
        } catch (const std::exception& e) {
          throw std::runtime_error("encounter " + std::to_string(indices[j]) + ": " + e.what());
        }
        std::lock_guard<std::mutex> lock(mutex);
        finished.push_back(std::move(row));
      },
      drain, std::chrono::milliseconds(remote ? 5 : 200));
  while (!remote_done) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
    remote_done = remote(sink);
  }
}

}  // namespace heliguard::campaign
