#include "common/shm_ports.hpp"

#include <algorithm>

namespace hfc {

std::vector<std::uint32_t> unicast_ports(const RtpsPorts& p, int domain, int id) {
  const std::uint32_t base = p.base + p.domain_id_gain * static_cast<std::uint32_t>(domain) +
                             p.participant_id_gain * static_cast<std::uint32_t>(id);
  return {base + p.offset_metatraffic_unicast, base + p.offset_user_unicast};
}

int max_participant_ids(const RtpsPorts& p) {
  const std::uint32_t top = std::max(p.offset_metatraffic_unicast, p.offset_user_unicast);
  if (p.participant_id_gain == 0 || top >= p.domain_id_gain) return 0;
  return static_cast<int>((p.domain_id_gain - top - 1) / p.participant_id_gain + 1);
}

int unused_participant_id(const RtpsPorts& p, int domain, const std::function<bool(std::uint32_t port)>& used) {
  for (int id = 0; id < max_participant_ids(p); ++id) {
    bool free = true;
    for (const std::uint32_t port : unicast_ports(p, domain, id)) free = free && !used(port);
    if (free) return id;
  }
  return -1;
}

std::vector<std::string> shm_port_files(std::uint32_t port) {
  const std::string stem = "fastrtps_port" + std::to_string(port);
  return {stem, stem + "_el", "sem." + stem + "_mutex"};
}

}  // namespace hfc
