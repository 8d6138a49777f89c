#include "common/owned_mutex.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <mutex>
#include <thread>

namespace hfc {
namespace {

TEST(OwnedMutex, TryLockByItsOwnerFails) {
  OwnedMutex m;
  std::lock_guard<OwnedMutex> held(m);
  EXPECT_TRUE(m.owned_by_caller());
  EXPECT_FALSE(m.try_lock());  // std::mutex: undefined behaviour
  EXPECT_TRUE(m.owned_by_caller());  // and still held: the failed try changed nothing
}

TEST(OwnedMutex, TryLockWhileAnotherThreadHoldsItFails) {
  OwnedMutex m;
  std::atomic<bool> held{false}, release{false};
  std::thread other([&] {
    std::lock_guard<OwnedMutex> lock(m);
    held = true;
    while (!release) std::this_thread::yield();
  });
  while (!held) std::this_thread::yield();
  EXPECT_FALSE(m.owned_by_caller());
  EXPECT_FALSE(m.try_lock());
  release = true;
  other.join();
  ASSERT_TRUE(m.try_lock());  // free now
  EXPECT_TRUE(m.owned_by_caller());
  m.unlock();
  EXPECT_FALSE(m.owned_by_caller());
}

TEST(OwnedMutex, UnlockedByItsOwnerItCanBeTakenAgain) {
  OwnedMutex m;
  {
    std::unique_lock<OwnedMutex> lock(m, std::try_to_lock);
    ASSERT_TRUE(lock.owns_lock());
  }
  EXPECT_FALSE(m.owned_by_caller());
  std::thread other([&] {
    std::unique_lock<OwnedMutex> lock(m, std::try_to_lock);
    EXPECT_TRUE(lock.owns_lock());
    EXPECT_TRUE(m.owned_by_caller());
  });
  other.join();
  EXPECT_TRUE(m.try_lock());
  m.unlock();
}

}  // namespace
}  // namespace hfc
