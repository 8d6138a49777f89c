// The participant as built from config/dds/hfc_profiles.xml on UDP loopback: the transport stays on
// 127.0.0.1, and its message size is raised from the profile's 1400 bytes (for links between hosts) to
// one datagram per record batch.  A real participant on a domain of its own (loopback only).
#include "common/dds/participant.hpp"

#include <gtest/gtest.h>

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>

#include <memory>

namespace hfc::dds {
namespace {

using eprosima::fastdds::rtps::UDPv4TransportDescriptor;

DdsConfig loopback_udp() {
  DdsConfig c;
  c.domain = 201;
  c.transport = "udp";
  c.profiles_file = std::string(HFC_SOURCE_DIR) + "/config/dds/hfc_profiles.xml";
  return c;
}

std::shared_ptr<UDPv4TransportDescriptor> udp_of(const Participant& p) {
  for (const auto& t : p.get()->get_qos().transport().user_transports)
    if (auto u = std::dynamic_pointer_cast<UDPv4TransportDescriptor>(t)) return u;
  return nullptr;
}

TEST(Participant, OnLoopbackARecordBatchIsOneDatagram) {
  Participant p(loopback_udp(), 6, "participant_test");
  const auto udp = udp_of(p);
  ASSERT_TRUE(udp);
  EXPECT_EQ(udp->maxMessageSize, kLoopbackMessageSize);
  EXPECT_GE(udp->sendBufferSize, kLoopbackMessageSize);
  ASSERT_EQ(udp->interfaceWhiteList.size(), 1u);
  EXPECT_EQ(udp->interfaceWhiteList.front(), "127.0.0.1");
  EXPECT_GE(udp->maxInitialPeersRange, 2u * 6u + 8u);  // every participant of the swarm is found
}

TEST(Participant, TheProfileItselfKeepsFragmentsForLinksBetweenHosts) {
  load_profiles(loopback_udp());
  eprosima::fastdds::dds::DomainParticipantQos qos;
  ASSERT_EQ(eprosima::fastdds::dds::DomainParticipantFactory::get_instance()->get_participant_qos_from_profile(
                "hfc_udp", qos),
            ReturnCode_t::RETCODE_OK);
  std::shared_ptr<UDPv4TransportDescriptor> udp;
  for (const auto& t : qos.transport().user_transports)
    if (auto u = std::dynamic_pointer_cast<UDPv4TransportDescriptor>(t)) udp = u;
  ASSERT_TRUE(udp);
  EXPECT_EQ(udp->maxMessageSize, 1400u);  // what a host with dds.address 10.x or a container gets
}

}  // namespace
}  // namespace hfc::dds
