// The work pool and its per-key queues: a key's tasks run one at a time in order, keys
// run side by side, and a key that holds its limit refuses more.

#include "core/concurrency/work_pool.h"

#include <atomic>
#include <chrono>
#include <future>
#include <mutex>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

namespace semap {
namespace {

constexpr auto kPatience = std::chrono::seconds(60);

TEST(WorkPool, RunsEveryTaskPostedBeforeItIsDestroyed) {
  std::atomic<int> ran{0};
  {
    WorkPool pool(2);
    for (int i = 0; i < 100; ++i) pool.Post([&] { ++ran; });
  }
  EXPECT_EQ(ran.load(), 100);
}

TEST(SerialQueues, AKeysTasksRunOneAtATimeInTheOrderPosted) {
  WorkPool pool(2);
  std::mutex mutex;
  std::vector<int> order;
  std::atomic<int> running{0}, most_at_once{0};
  {
    SerialQueues queues(pool, 1000);
    for (int i = 0; i < 200; ++i) {
      ASSERT_TRUE(queues.Post("site", [&, i] {
        const int now = ++running;
        most_at_once = std::max(most_at_once.load(), now);
        {
          std::lock_guard<std::mutex> lock(mutex);
          order.push_back(i);
        }
        --running;
      }));
    }
  }  // waits for the key's tasks
  ASSERT_EQ(order.size(), 200u);
  for (int i = 0; i < 200; ++i) EXPECT_EQ(order[static_cast<std::size_t>(i)], i);
  EXPECT_EQ(most_at_once.load(), 1);
}

// Two keys on two threads: the second key's task runs while the first key's is blocked.
TEST(SerialQueues, DifferentKeysRunSideBySide) {
  WorkPool pool(2);
  SerialQueues queues(pool, 4);
  std::promise<void> release;
  std::shared_future<void> released = release.get_future().share();
  ASSERT_TRUE(queues.Post("a", [released] { released.wait(); }));
  std::promise<void> b_ran;
  ASSERT_TRUE(queues.Post("b", [&] { b_ran.set_value(); }));
  EXPECT_EQ(b_ran.get_future().wait_for(kPatience), std::future_status::ready);
  release.set_value();
}

TEST(SerialQueues, AKeyHoldingItsLimitRefusesMoreAndTakesMoreOnceItRan) {
  WorkPool pool(1);
  SerialQueues queues(pool, 1);
  std::promise<void> release, started;
  std::shared_future<void> released = release.get_future().share();
  ASSERT_TRUE(queues.Post("a", [&started, released] {
    started.set_value();
    released.wait();
  }));
  started.get_future().wait();  // running: not counted against the limit
  ASSERT_TRUE(queues.Post("a", [] {}));   // waiting
  EXPECT_EQ(queues.queued("a"), 2u);
  EXPECT_FALSE(queues.Post("a", [] {}));  // over the limit
  EXPECT_EQ(queues.refused(), 1u);
  std::promise<void> other;
  EXPECT_TRUE(queues.Post("b", [&] { other.set_value(); }));         // another key is not limited by it
  release.set_value();
  EXPECT_EQ(other.get_future().wait_for(kPatience), std::future_status::ready);
  const auto deadline = std::chrono::steady_clock::now() + kPatience;
  while (queues.queued("a") > 0 && std::chrono::steady_clock::now() < deadline) std::this_thread::yield();
  std::promise<void> again;
  EXPECT_TRUE(queues.Post("a", [&] { again.set_value(); }));
  EXPECT_EQ(again.get_future().wait_for(kPatience), std::future_status::ready);
}

}  // namespace
}  // namespace semap
