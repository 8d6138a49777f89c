#include "common/discovery_servers.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace hfc {
namespace {

using testing::HasSubstr;

std::string why(const std::string& list) {
  try {
    parse_discovery_servers(list);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(accepted)";
}

TEST(DiscoveryServers, OneAddressIsServerZeroOnTheDefaultPort) {
  const auto s = parse_discovery_servers("10.77.1.4");
  ASSERT_EQ(s.size(), 1u);
  EXPECT_EQ(s[0].id, 0);
  EXPECT_EQ(s[0].ip, "10.77.1.4");
  EXPECT_EQ(s[0].port, 11811);
  EXPECT_EQ(s[0].guid_prefix, "44.53.00.5f.45.50.52.4f.53.49.4d.41");
}

TEST(DiscoveryServers, PositionIsTheIdAndEmptyEntriesSkipIds) {
  const auto s = parse_discovery_servers("127.0.0.1:14520;;172.28.0.2:11812");
  ASSERT_EQ(s.size(), 2u);
  EXPECT_EQ(s[0].port, 14520);
  EXPECT_EQ(s[1].id, 2);
  EXPECT_EQ(s[1].ip, "172.28.0.2");
  EXPECT_EQ(s[1].port, 11812);
  EXPECT_EQ(s[1].guid_prefix, "44.53.02.5f.45.50.52.4f.53.49.4d.41");
}

TEST(DiscoveryServers, IdsAboveNineAreHex) {
  std::string list;
  for (int i = 0; i < 17; ++i) list += ";";
  const auto s = parse_discovery_servers(list + "127.0.0.1");
  ASSERT_EQ(s.size(), 1u);
  EXPECT_EQ(s[0].id, 17);
  EXPECT_EQ(s[0].guid_prefix, "44.53.11.5f.45.50.52.4f.53.49.4d.41");
}

TEST(DiscoveryServers, RejectsWithTheEntryAndTheReason) {
  EXPECT_THAT(why(""), HasSubstr("names no server"));
  EXPECT_THAT(why(";;"), HasSubstr("names no server"));
  EXPECT_THAT(why("localhost:11811"), HasSubstr("'localhost' is not a unicast IPv4 address"));
  EXPECT_THAT(why("0.0.0.0"), HasSubstr("is not a unicast IPv4"));
  EXPECT_THAT(why("239.255.0.1"), HasSubstr("is not a unicast IPv4"));
  EXPECT_THAT(why("255.255.255.255"), HasSubstr("is not a unicast IPv4"));
  EXPECT_THAT(why("127.0.0.1:"), HasSubstr("port '' is not in 1..65535"));
  EXPECT_THAT(why("127.0.0.1:0"), HasSubstr("port '0'"));
  EXPECT_THAT(why("127.0.0.1:65536"), HasSubstr("port '65536'"));
  EXPECT_THAT(why("127.0.0.1:11811x"), HasSubstr("port '11811x'"));
  EXPECT_THAT(why("127.0.0.1:-5"), HasSubstr("port '-5'"));
  std::string many;
  for (int i = 0; i < 256; ++i) many += ";";
  EXPECT_THAT(why(many + "127.0.0.1"), HasSubstr("more than 256 server ids"));
}

}  // namespace
}  // namespace hfc
