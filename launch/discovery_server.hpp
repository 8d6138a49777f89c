#pragma once
// The Fast DDS discovery server hfc_launch can start: Debian's fast-discovery-server binary (not the
// `fastdds discovery` wrapper, which orphans the server on SIGTERM and binds 0.0.0.0), run with a
// profile whose only transport is UDP whitelisted to the server's own address.
#include <string>

#include "common/discovery_servers.hpp"

namespace hfc::launch {

/// The XML profile of `server`: SERVER discovery, its id's GUID prefix, builtin transports off, UDPv4
/// whitelisted to server.ip, and one metatraffic unicast locator server.ip:server.port.
std::string discovery_server_profile(const DiscoveryServer& server);

/// The fast-discovery-server executable: $HFC_DISCOVERY_SERVER_BIN, else the first on PATH; empty if none.
std::string find_discovery_server_binary();

}  // namespace hfc::launch
