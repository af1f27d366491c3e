// The fixed slot pool: reserved once, shared handles, waiting as backpressure.
#include "budgets/frame_pool.hpp"
#include "engine/util/error.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <thread>

namespace wt {
namespace {

TEST(SlotPool, ReservesItsBytesOnceAndReleasesThem) {
  MemoryAccount account;
  {
    SlotPool<int> pool(3, 100, account);
    EXPECT_TRUE(pool.reserved());
    EXPECT_EQ(account.current(), 300);
    auto a = pool.acquire([] { return false; });
    auto b = pool.acquire([] { return false; });
    EXPECT_EQ(account.current(), 300);  // slots are not allocated per use
  }
  EXPECT_EQ(account.current(), 0);
  EXPECT_EQ(account.peak(), 300);
}

TEST(SlotPool, RefusedByTheCap) {
  MemoryAccount account(250);
  SlotPool<int> pool(3, 100, account);
  EXPECT_FALSE(pool.reserved());
  EXPECT_EQ(account.current(), 0);
}

TEST(SlotPool, ASlotReturnsWhenItsLastHandleGoes) {
  MemoryAccount account;
  SlotPool<int> pool(1, 8, account);
  auto a = pool.acquire([] { return false; });
  ASSERT_TRUE(a);
  *a = 42;
  auto shared = a;  // the window and the writer
  a.reset();
  EXPECT_EQ(pool.free_slots(), 0);
  EXPECT_EQ(*shared, 42);
  // Nothing free: acquire gives up when told to.
  EXPECT_FALSE(pool.acquire([] { return true; }));
  shared.reset();
  EXPECT_EQ(pool.free_slots(), 1);
  EXPECT_TRUE(pool.acquire([] { return false; }));
}

// Order, not time: the waiter is seen waiting (its give-up check runs while it blocks),
// nothing is acquired before the release, and the acquisition comes after it.
TEST(SlotPool, AcquireWaitsForARelease) {
  MemoryAccount account;
  SlotPool<int> pool(1, 8, account);
  auto held = pool.acquire([] { return false; });
  std::atomic<bool> waiting{false}, released{false}, got{false}, after_release{false};
  std::thread waiter([&] {
    auto h = pool.acquire([&] {
      waiting = true;  // called between timed waits: the waiter is blocked on the pool
      return false;
    });
    after_release = released.load();
    got = static_cast<bool>(h);
  });
  while (!waiting.load() && !got.load()) std::this_thread::yield();
  EXPECT_FALSE(got.load());  // still waiting: the pool is the backpressure
  released = true;
  held.reset();
  waiter.join();
  EXPECT_TRUE(got.load());
  EXPECT_TRUE(after_release.load());
  EXPECT_GT(pool.waited_seconds(), 0.0);  // the wait was counted
}

TEST(AccountedBytes, ThrowsNamingWhatDidNotFit) {
  MemoryAccount account(100);
  AccountedBytes a(&account, 60, "a keyframe");
  try {
    AccountedBytes b(&account, 60, "another keyframe");
    ADD_FAILURE();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("another keyframe"), std::string::npos);
  }
  EXPECT_EQ(account.current(), 60);
}

}  // namespace
}  // namespace wt
