// RebuildPolicy with a fake clock: when a cut-off agent rebuilds, and when it gives up.
#include "agents/rebuild_policy.hpp"

#include <gtest/gtest.h>

namespace hfc::agents {
namespace {

using Interface = RebuildPolicy::Interface;

TEST(RebuildPolicy, ThreeRebuiltParticipantsInARowThatFlyNothingGiveUp) {
  RebuildPolicy p(30.0);
  EXPECT_TRUE(p.node_ended(5000));  // the first node flew, then was cut off: rebuild
  EXPECT_EQ(p.idle(), 0);
  EXPECT_TRUE(p.node_ended(0));
  EXPECT_TRUE(p.node_ended(0));
  EXPECT_EQ(p.idle(), 2);
  EXPECT_FALSE(p.node_ended(0));
  EXPECT_EQ(p.idle(), 3);
}

TEST(RebuildPolicy, ARebuildThatFliesResetsTheCount) {
  RebuildPolicy p(30.0);
  EXPECT_TRUE(p.node_ended(0));
  EXPECT_TRUE(p.node_ended(0));
  EXPECT_TRUE(p.node_ended(1));  // it rejoined and flew one step: the plant is there
  EXPECT_EQ(p.idle(), 0);
  EXPECT_TRUE(p.node_ended(0));
  EXPECT_TRUE(p.node_ended(0));
  EXPECT_FALSE(p.node_ended(0));
}

TEST(RebuildPolicy, AnInterfaceThatIsUpIsNotWaitedFor) {
  RebuildPolicy p(30.0);
  p.node_ended(10);
  EXPECT_EQ(p.interface(true, 100.0), Interface::kUp);
  EXPECT_FALSE(p.waited());
}

TEST(RebuildPolicy, ADownInterfaceIsWaitedForAtMostTheTimeoutFromTheFirstPoll) {
  RebuildPolicy p(30.0);
  p.node_ended(10);
  EXPECT_EQ(p.interface(false, 100.0), Interface::kWait);
  EXPECT_TRUE(p.waited());
  EXPECT_EQ(p.interface(false, 129.9), Interface::kWait);
  EXPECT_EQ(p.interface(false, 130.1), Interface::kGiveUp);
}

TEST(RebuildPolicy, EachRebuildWaitsForItsInterfaceAfresh) {
  RebuildPolicy p(30.0);
  p.node_ended(10);
  EXPECT_EQ(p.interface(false, 100.0), Interface::kWait);
  EXPECT_EQ(p.interface(true, 120.0), Interface::kUp);  // up after 20 s
  p.node_ended(10);
  EXPECT_FALSE(p.waited());
  EXPECT_EQ(p.interface(false, 500.0), Interface::kWait);  // 30 s from now, not from the first wait
  EXPECT_EQ(p.interface(false, 529.0), Interface::kWait);
  EXPECT_EQ(p.interface(false, 531.0), Interface::kGiveUp);
}

}  // namespace
}  // namespace hfc::agents
