#pragma once
// How the processes talk: the `dds:` section of a scenario (pure data; the DDS runner only, hfc_sim
// ignores it).  common/dds/participant.hpp turns it into a participant.
#include <string>

namespace hfc {

struct DdsConfig {
  int domain = 0;                     ///< DDS domain id, 0..232
  std::string profiles_file;          ///< Fast DDS XML profiles, absolute (resolved against the config file)
  std::string transport = "shm";      ///< "shm" | "udp": selects participant profile hfc_<transport>
  double ready_timeout = 30.0;        ///< [s] the plant waits this long for every agent to be ready
  double step_timeout = 10.0;         ///< [s] a lockstep wait longer than this is an error
  bool realtime = false;              ///< pace steps to wall time instead of lockstep
  double rate_factor = 1.0;           ///< real-time speed-up (2 = twice as fast as real time), > 0
  /// The plant's and the agents' SCHED_FIFO priority, 1..99, with their memory locked
  /// (app/realtime_scheduling.hpp); 0: normal scheduling.  The monitor is not in the loop and ignores it.
  int rt_priority = 0;
  double edge_stale_after = 0.5;      ///< [s] wall time without a sample before an edge shows STALE
  double edge_lost_after = 2.0;       ///< [s] ... and LOST; > edge_stale_after
  /// [s] an agent that, once flying, gets no state from the plant, or only states saying its commands
  /// do not arrive (UavState.agent_lost), for this long rebuilds its DDS participant and rejoins as a
  /// restarted agent would; >= 1.5 x step_timeout (default 2 x step_timeout).
  double rebuild_after = 20.0;
  /// UDP only: this host's address.  The hfc_udp profile's 127.0.0.1 (whitelist, locators, peers) is
  /// replaced by it, for hosts on one private network (namespaces, containers).  Env HFC_DDS_ADDRESS.
  std::string address = "127.0.0.1";
  // Simple discovery across hosts lists every host's address in env HFC_DDS_PEERS (comma-separated):
  // they replace the profile's unicast initial peers.
  /// UDP only: Fast DDS discovery servers, "IP[:PORT]" (port 11811 by default), ';'-separated, the
  /// position being the server id (Fast DDS's ROS_DISCOVERY_SERVER convention; env ROS_DISCOVERY_SERVER
  /// overrides).  Empty: simple discovery over unicast initial peers.
  std::string discovery_server;
  /// DDS Security: the swarm's credentials directory (hfc_credentials writes it), absolute (resolved
  /// against the config file); each participant uses DIR/ca.pem, DIR/governance.p7s and its own
  /// DIR/<participant>/{cert.pem,key.pem,permissions.p7s}.  Empty: no security.  Env HFC_DDS_SECURITY
  /// overrides.  A participant whose credentials are missing or refused does not start.
  std::string security;
  /// The state and command streams batched (idl/hfc.idl): one sample per step carries every UAV's state,
  /// and one per agent process and round its agents' commands, instead of one per UAV.  For agent
  /// containers (hfc_launch --agents-per-process); not with DDS Security, whose grants are per UAV topic.
  bool batched_lockstep = false;
};

/// Why dds.batched_lockstep refuses DDS Security.
inline constexpr const char* kBatchedNeedsNoSecurity =
    "cannot be used with DDS Security: the security grants are per UAV topic, and a batch carries several "
    "UAVs' states or commands on one topic (docs/security.md)";

/// Why dds.security refuses transport shm (docs/security.md).
inline constexpr const char* kSecurityNeedsUdp =
    "needs dds.transport udp: over shared memory, Fast DDS 2.9.1 left 1 to 3 of the 6 agents unauthenticated "
    "with some peer for 30 s in each of 3 runs here, while UDP loopback matched every pair";

}  // namespace hfc
