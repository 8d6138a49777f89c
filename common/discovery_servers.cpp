#include "common/discovery_servers.hpp"

#include <arpa/inet.h>

#include <cstdio>
#include <stdexcept>

namespace hfc {
namespace {

bool unicast_ipv4(const std::string& ip) {
  in_addr a{};
  if (inet_pton(AF_INET, ip.c_str(), &a) != 1) return false;
  const std::uint32_t h = ntohl(a.s_addr);
  return h != 0 && (h >> 28) != 0xE && h != 0xFFFFFFFFu;  // not "any", multicast or broadcast
}

}  // namespace

std::vector<DiscoveryServer> parse_discovery_servers(const std::string& list) {
  std::vector<DiscoveryServer> out;
  std::size_t begin = 0;
  for (int id = 0;; ++id) {
    const std::size_t end = std::min(list.find(';', begin), list.size());
    const std::string item = list.substr(begin, end - begin);
    if (!item.empty()) {
      if (id > 255) throw std::invalid_argument("'" + list + "': more than 256 server ids");
      DiscoveryServer s;
      s.id = id;
      const std::size_t colon = item.rfind(':');
      s.ip = item.substr(0, colon);
      if (colon != std::string::npos) {
        const std::string p = item.substr(colon + 1);
        const bool digits = !p.empty() && p.size() <= 5 && p.find_first_not_of("0123456789") == std::string::npos;
        s.port = digits ? std::stoi(p) : 0;
        if (s.port <= 0 || s.port > 65535)
          throw std::invalid_argument("'" + item + "': port '" + p + "' is not in 1..65535");
      }
      if (!unicast_ipv4(s.ip)) throw std::invalid_argument("'" + item + "': '" + s.ip + "' is not a unicast IPv4 address");
      char prefix[40];
      std::snprintf(prefix, sizeof prefix, "44.53.%02x.5f.45.50.52.4f.53.49.4d.41", static_cast<unsigned>(id));
      s.guid_prefix = prefix;
      out.push_back(s);
    }
    if (end == list.size()) break;
    begin = end + 1;
  }
  if (out.empty()) throw std::invalid_argument("'" + list + "' names no server");
  return out;
}

}  // namespace hfc
