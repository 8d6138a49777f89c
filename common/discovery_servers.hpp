#pragma once
// Fast DDS discovery servers, as Fast DDS's ROS_DISCOVERY_SERVER names them: "IP[:PORT]" entries
// separated by ';', the position being the server id.  Pure parsing, shared by the participant (which
// becomes a client of every server) and hfc_launch (which can start server 0).
#include <string>
#include <vector>

namespace hfc {

struct DiscoveryServer {
  int id = 0;                  ///< 0..255, the entry's position in the list
  std::string ip;              ///< unicast IPv4
  int port = 11811;            ///< UDP port of its metatraffic locator
  std::string guid_prefix;     ///< "44.53.<id>.5f.45.50.52.4f.53.49.4d.41" (Fast DDS's convention)
};

/// Parses `list`; an empty entry skips an id ("127.0.0.1;;10.0.0.2" names ids 0 and 2).  Throws
/// std::invalid_argument naming the entry and the reason: not unicast IPv4, a bad port, more than
/// 256 ids, or no server at all.
std::vector<DiscoveryServer> parse_discovery_servers(const std::string& list);

}  // namespace hfc
