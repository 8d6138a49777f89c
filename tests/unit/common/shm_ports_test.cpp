#include "common/shm_ports.hpp"

#include <set>

#include <gtest/gtest.h>

namespace hfc {
namespace {

TEST(ShmPorts, UnicastPortsFollowTheRtpsWellKnownPorts) {
  // DDS-RTPS 9.6.1.1: domain 0, participant 0 -> 7410 / 7411; participant 3 on domain 1 -> 7400 + 250 +
  // 10 + 6 = 7666 and 7667.
  const RtpsPorts p;
  EXPECT_EQ(unicast_ports(p, 0, 0), (std::vector<std::uint32_t>{7410, 7411}));
  EXPECT_EQ(unicast_ports(p, 1, 3), (std::vector<std::uint32_t>{7666, 7667}));
  // 120 ids: id 119 uses 7400 + 10 + 238 = 7648 and 7649, still below domain 1's 7650.
  EXPECT_EQ(max_participant_ids(p), 120);
  EXPECT_LT(unicast_ports(p, 0, 119)[1], p.base + p.domain_id_gain);
}

TEST(ShmPorts, TakesTheLowestIdNoneOfWhosePortsWasEverCreated) {
  // Given ids 0-2 in use (live participants) and id 3's user port left by a killed one, Then id 4.
  const RtpsPorts p;
  const std::set<std::uint32_t> used = {7410, 7411, 7412, 7413, 7414, 7415, 7417};
  EXPECT_EQ(unused_participant_id(p, 0, [&](std::uint32_t port) { return used.count(port) > 0; }), 4);
  EXPECT_EQ(unused_participant_id(p, 0, [](std::uint32_t) { return false; }), 0);
  EXPECT_EQ(unused_participant_id(p, 0, [](std::uint32_t) { return true; }), -1);
}

TEST(ShmPorts, NamesTheThreeFilesFastDdsLeavesBehind) {
  // As seen in /dev/shm during a domain-150 flight: fastrtps_port44911, fastrtps_port44911_el,
  // sem.fastrtps_port44911_mutex.
  EXPECT_EQ(shm_port_files(44911),
            (std::vector<std::string>{"fastrtps_port44911", "fastrtps_port44911_el", "sem.fastrtps_port44911_mutex"}));
}

}  // namespace
}  // namespace hfc
