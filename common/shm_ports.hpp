#pragma once
// Which participant id an SHM participant should take, so that no other process writes to a stale copy
// of its ports.  Pure: the caller says which ports are in use.
//
// Why (Fast DDS 2.9.1, src/cpp/rtps/transport/shared_mem/SharedMemGlobal.hpp): a writer keeps every
// remote SHM port it has sent to mapped (SharedMemTransport::opened_ports_).  When a participant ends,
// killed or deleted, its port segment stays while other processes hold it.  The next participant that
// opens that port number finds it "zombie" (its lock file unlocked), removes the segment and creates a
// new one; but the writers' mappings still point at the removed segment, whose PortNode still says
// is_port_ok, so they go on pushing into memory nobody reads, and never reopen the port.  The new
// participant discovers everyone and hears nothing on its unicast port: a restarted or rebuilt agent
// never gets a state (dds_kill_restart failed so, exit 4 after three rebuilds on the same port).
// Fast DDS's fix marks the old node not-OK before removing it (eProsima/Fast-DDS PR #4728), which
// 2.9.1 lacks.  Fast DDS's automatic ids start at the process's counter and walk up to the first port
// it can lock, which is exactly the dead participant's.  Taking the lowest id none of whose ports has
// ever been created (no file in /dev/shm) avoids every stale mapping.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace hfc {

/// RTPS well-known port parameters (DDS-RTPS 2.2, 9.6.1.1); Fast DDS's defaults.
struct RtpsPorts {
  std::uint32_t base = 7400;                  ///< PB
  std::uint32_t domain_id_gain = 250;         ///< DG
  std::uint32_t participant_id_gain = 2;      ///< PG
  std::uint32_t offset_metatraffic_unicast = 10;  ///< d1
  std::uint32_t offset_user_unicast = 11;         ///< d3
};

/// The unicast ports of participant `id` on `domain`: metatraffic (PB + DG domain + d1 + PG id) and
/// user data (PB + DG domain + d3 + PG id).
std::vector<std::uint32_t> unicast_ports(const RtpsPorts& p, int domain, int id);

/// Ids whose unicast ports stay inside the domain's port range (below the next domain's base).
int max_participant_ids(const RtpsPorts& p);

/// The lowest id none of whose unicast ports is `used`, or -1 when every id has one.
int unused_participant_id(const RtpsPorts& p, int domain, const std::function<bool(std::uint32_t port)>& used);

/// The files in /dev/shm by which Fast DDS's SHM transport shows that port `port` was ever created: its
/// segment, its lock and its mutex.
std::vector<std::string> shm_port_files(std::uint32_t port);

}  // namespace hfc
