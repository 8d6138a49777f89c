#include "launch/discovery_server.hpp"

#include <unistd.h>

#include <cstdlib>
#include <sstream>

namespace hfc::launch {

std::string discovery_server_profile(const DiscoveryServer& server) {
  std::ostringstream x;
  x << R"(<?xml version="1.0" encoding="UTF-8"?>
<!-- Written by hfc_launch: Fast DDS discovery server )" << server.id << " on " << server.ip << ":" << server.port
    << R"(, no other address, no multicast. -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>hfc_ds_udp</transport_id>
        <type>UDPv4</type>
        <interfaceWhiteList><address>)" << server.ip << R"(</address></interfaceWhiteList>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="hfc_discovery_server" is_default_profile="true">
      <rtps>
        <prefix>)" << server.guid_prefix << R"(</prefix>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports><transport_id>hfc_ds_udp</transport_id></userTransports>
        <builtin>
          <discovery_config>
            <discoveryProtocol>SERVER</discoveryProtocol>
            <!-- the server's routine period (450 ms by default): matches sooner, as the clients' -->
            <clientAnnouncementPeriod><sec>0</sec><nanosec>50000000</nanosec></clientAnnouncementPeriod>
          </discovery_config>
          <metatrafficUnicastLocatorList>
            <locator><udpv4><address>)" << server.ip << "</address><port>" << server.port << R"(</port></udpv4></locator>
          </metatrafficUnicastLocatorList>
        </builtin>
      </rtps>
    </participant>
  </profiles>
</dds>
)";
  return x.str();
}

std::string find_discovery_server_binary() {
  if (const char* env = std::getenv("HFC_DISCOVERY_SERVER_BIN"); env && *env) return env;
  const char* path = std::getenv("PATH");
  std::stringstream dirs(path ? path : "/usr/bin:/bin");
  for (std::string dir; std::getline(dirs, dir, ':');) {
    const std::string candidate = (dir.empty() ? std::string(".") : dir) + "/fast-discovery-server";
    if (access(candidate.c_str(), X_OK) == 0) return candidate;
  }
  return "";
}

}  // namespace hfc::launch
