// The shared parallel loop: every item once, the first failure rethrown after the workers
// stopped, the caller's poll run to the end.
#include <heliguard/common/parallel.h>

#include <gtest/gtest.h>

#include <atomic>
#include <stdexcept>
#include <vector>

namespace heliguard::common {
namespace {

TEST(ParallelForTest, EveryItemRunsOnceAndPollSeesTheEnd) {
  for (int threads : {1, 2, 5}) {
    std::vector<std::atomic<int>> runs(1000);
    std::atomic<long> done{0};
    long polled_done = -1;
    int polls = 0;
    ParallelFor(
        runs.size(), threads,
        [&](std::size_t i) {
          runs[i].fetch_add(1);
          done.fetch_add(1);
        },
        [&] {
          ++polls;
          polled_done = done.load();
        });
    for (std::size_t i = 0; i < runs.size(); ++i) ASSERT_EQ(runs[i].load(), 1) << i;
    EXPECT_GE(polls, 1);
    EXPECT_EQ(polled_done, 1000);  // the last poll comes after the last item
  }
}

TEST(ParallelForTest, TheFirstFailureStopsTheHandOutAndIsRethrown) {
  std::atomic<long> started{0};
  try {
    ParallelFor(100000, 2, [&](std::size_t i) {
      started.fetch_add(1);
      if (i == 10) throw std::runtime_error("item 10 failed");
    });
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "item 10 failed");
  }
  EXPECT_LT(started.load(), 100000);
}

TEST(ParallelForTest, AThrowingPollStopsTheWorkers) {
  std::atomic<long> started{0};
  EXPECT_THROW(ParallelFor(
                   1000000, 2, [&](std::size_t) { started.fetch_add(1); },
                   [] { throw std::logic_error("the sink failed"); }, std::chrono::milliseconds(1)),
               std::logic_error);
  EXPECT_LT(started.load(), 1000000);
  EXPECT_THROW(ParallelFor(1, 0, [](std::size_t) {}), std::invalid_argument);
  int calls = 0;
  ParallelFor(0, 3, [](std::size_t) {}, [&] { ++calls; });  // nothing to do: one poll, at once
  EXPECT_EQ(calls, 1);
}

}  // namespace
}  // namespace heliguard::common
