// The shared parallel loop: every item once, the first failure rethrown after the workers
// stopped, the caller's poll run to the end.
#include <heliguard/common/parallel.h>

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <stdexcept>
#include <thread>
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

// The items after the failing one take 1 ms each: the other worker would need the thrower held
// off between its throw and the stop for 20 s (20,000 items) to run them all, where stopping takes
// microseconds. (Items that take no time let a worker run them all before the failure is seen,
// on a loaded machine.)
TEST(ParallelForTest, TheFirstFailureStopsTheHandOutAndIsRethrown) {
  std::atomic<long> started{0};
  try {
    ParallelFor(20000, 2, [&](std::size_t i) {
      started.fetch_add(1);
      if (i == 10) throw std::runtime_error("item 10 failed");
      if (i > 10) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    });
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "item 10 failed");
  }
  EXPECT_LT(started.load(), 20000);
}

TEST(ParallelForTest, AThrowingPollStopsTheWorkers) {
  std::atomic<long> started{0};
  // 20,000 items of 1 ms: 10 s on two workers, where the first poll throws after 1 ms.
  EXPECT_THROW(ParallelFor(
                   20000, 2,
                   [&](std::size_t) {
                     started.fetch_add(1);
                     std::this_thread::sleep_for(std::chrono::milliseconds(1));
                   },
                   [] { throw std::logic_error("the sink failed"); }, std::chrono::milliseconds(1)),
               std::logic_error);
  EXPECT_LT(started.load(), 20000);
  EXPECT_THROW(ParallelFor(1, 0, [](std::size_t) {}), std::invalid_argument);
  int calls = 0;
  ParallelFor(0, 3, [](std::size_t) {}, [&] { ++calls; });  // nothing to do: one poll, at once
  EXPECT_EQ(calls, 1);
}

}  // namespace
}  // namespace heliguard::common
