#include "common/dds/participant.hpp"

#include <arpa/inet.h>
#include <ifaddrs.h>
#include <net/if.h>
#include <netinet/in.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <stdexcept>
#include <vector>

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastrtps/attributes/LibrarySettingsAttributes.h>
#include <fastrtps/xmlparser/XMLProfileManager.h>
#include <fastrtps/utils/IPLocator.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>

#include "common/discovery_servers.hpp"
#include "common/security_files.hpp"
#include "common/shm_ports.hpp"

namespace hfc::dds {
namespace {

using eprosima::fastdds::rtps::SharedMemTransportDescriptor;
using eprosima::fastdds::rtps::UDPv4TransportDescriptor;

fdds::DomainParticipantFactory* factory() { return fdds::DomainParticipantFactory::get_instance(); }

// Refuses anything that is not loopback or shared memory.  Returns the reason, empty if acceptable.
std::string loopback_problem(const fdds::DomainParticipantQos& qos) {
  if (qos.transport().use_builtin_transports)
    return "it enables the builtin transports (every interface, multicast discovery)";
  if (qos.transport().user_transports.empty()) return "it defines no transport";
  for (const auto& t : qos.transport().user_transports) {
    if (auto udp = std::dynamic_pointer_cast<UDPv4TransportDescriptor>(t)) {
      if (udp->interfaceWhiteList.empty()) return "its UDPv4 transport has no interfaceWhiteList";
      continue;
    }
    if (std::dynamic_pointer_cast<SharedMemTransportDescriptor>(t)) continue;
    return "it uses a transport other than SHM or whitelisted UDPv4";
  }
  const auto& b = qos.wire_protocol().builtin;
  if (!b.metatrafficMulticastLocatorList.empty() || !qos.wire_protocol().default_multicast_locator_list.empty())
    return "it lists a multicast locator";
  return "";
}

using eprosima::fastrtps::rtps::IPLocator;
using eprosima::fastrtps::rtps::Locator_t;

std::string env_or(const char* name, const std::string& fallback) {
  const char* v = std::getenv(name);
  return v && *v ? std::string(v) : fallback;
}

/// The credential files of participant `name` in `dir` (common/security_files.hpp), each checked to be a
/// readable file; throws naming the file and the reason.
SecurityFiles credentials(const std::string& dir, const std::string& name) {
  namespace fs = std::filesystem;
  const SecurityFiles c = security_files(dir, name);
  for (const std::string* f : c.all()) {
    std::error_code ec;
    if (!fs::is_regular_file(*f, ec))
      throw std::runtime_error("DDS Security (dds.security / HFC_DDS_SECURITY = " + dir + "): " + *f +
                               (fs::exists(*f, ec) ? ": not a regular file" : ": no such file") +
                               " (hfc_credentials makes a swarm's credentials)");
    std::ifstream in(*f);
    if (!in || in.peek() == std::ifstream::traits_type::eof())
      throw std::runtime_error("DDS Security (dds.security / HFC_DDS_SECURITY = " + dir + "): " + *f + ": " +
                               (in ? "empty" : std::strerror(errno)));
  }
  return c;
}

/// Turns on DDS Security's builtin plugins for `qos` with participant `name`'s credentials.
void enable_security(fdds::DomainParticipantQos& qos, const SecurityFiles& c) {
  auto& p = qos.properties().properties();
  const auto uri = [](const std::string& f) { return "file://" + std::filesystem::absolute(f).string(); };
  p.emplace_back("dds.sec.auth.plugin", "builtin.PKI-DH");
  p.emplace_back("dds.sec.auth.builtin.PKI-DH.identity_ca", uri(c.ca));
  p.emplace_back("dds.sec.auth.builtin.PKI-DH.identity_certificate", uri(c.cert));
  p.emplace_back("dds.sec.auth.builtin.PKI-DH.private_key", uri(c.key));
  p.emplace_back("dds.sec.access.plugin", "builtin.Access-Permissions");
  p.emplace_back("dds.sec.access.builtin.Access-Permissions.permissions_ca", uri(c.ca));
  p.emplace_back("dds.sec.access.builtin.Access-Permissions.governance", uri(c.governance));
  p.emplace_back("dds.sec.access.builtin.Access-Permissions.permissions", uri(c.permissions));
  p.emplace_back("dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC");
  // The authentication handshake travels in one unfragmented sample, whose buffer Fast DDS 2.9.1 sizes by
  // the transport's message size: with the 1400 bytes of the profile for hosts, every handshake failed
  // ("Cannot serialize ParticipantGenericMessage"; a handshake carries a certificate and a permissions
  // document, several kB).  So a secure participant sends datagrams of up to kLoopbackMessageSize on
  // every address, as on loopback.
  for (auto& t : qos.transport().user_transports)
    if (auto udp = std::dynamic_pointer_cast<UDPv4TransportDescriptor>(t))
      udp->maxMessageSize = std::max(udp->maxMessageSize, kLoopbackMessageSize);
}


/// A unicast IPv4 address this process may bind to: not multicast, not "any".
bool unicast_ipv4(const std::string& a) {
  Locator_t l;
  if (!IPLocator::isIPv4(a)) return false;
  IPLocator::setIPv4(l, a);
  return !IPLocator::isMulticast(l) && !IPLocator::isAny(l);
}

template <typename List>
void readdress(List& list, const std::string& address) {
  for (Locator_t& l : list)
    if (IPLocator::toIPv4string(l) == "127.0.0.1") IPLocator::setIPv4(l, address);
}

/// Moves a UDP profile from 127.0.0.1 to `address` and, if given, replaces its initial peers by
/// `peers` (one address per host).  On loopback it raises the UDP message size to
/// kLoopbackMessageSize (participant.hpp).  Throws with the reason on a bad address.
void place(fdds::DomainParticipantQos& qos, const std::string& address, const std::vector<std::string>& peers) {
  if (!unicast_ipv4(address))
    throw std::runtime_error("dds.address / HFC_DDS_ADDRESS '" + address + "' is not a unicast IPv4 address");
  bool udp = false;
  for (auto& t : qos.transport().user_transports)
    if (auto shared = std::dynamic_pointer_cast<UDPv4TransportDescriptor>(t)) {
      // A copy: the profile's descriptor is shared by every participant made from it in this process.
      auto d = std::make_shared<UDPv4TransportDescriptor>(*shared);
      t = d;
      udp = true;
      d->interfaceWhiteList = {address};
      if (address.rfind("127.", 0) == 0 && d->maxMessageSize < kLoopbackMessageSize)
        d->maxMessageSize = kLoopbackMessageSize;
    }
  if (!udp) {
    if (address != "127.0.0.1" || !peers.empty())
      throw std::runtime_error("dds.address and HFC_DDS_PEERS need transport udp (shared memory stays on one host)");
    return;
  }
  auto& b = qos.wire_protocol().builtin;
  readdress(qos.wire_protocol().default_unicast_locator_list, address);
  readdress(b.metatrafficUnicastLocatorList, address);
  readdress(b.initialPeersList, address);
  if (!peers.empty()) {  // simple discovery across hosts: every host's address is an initial peer
    b.initialPeersList.clear();
    for (const std::string& p : peers) {
      if (!unicast_ipv4(p)) throw std::runtime_error("dds.peers / HFC_DDS_PEERS: '" + p + "' is not a unicast IPv4 address");
      Locator_t l;
      IPLocator::setIPv4(l, p);
      b.initialPeersList.push_back(l);
    }
  }
}

/// Makes the participant a discovery-server client of `servers` (ROS_DISCOVERY_SERVER syntax).
/// Simple discovery's initial peers are dropped: a client learns its peers from the servers only.
void make_client(fdds::DomainParticipantQos& qos, const std::string& servers) {
  std::vector<DiscoveryServer> list;
  try {
    list = parse_discovery_servers(servers);
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(std::string("dds.discovery_server / ROS_DISCOVERY_SERVER: ") + e.what());
  }
  auto& d = qos.wire_protocol().builtin.discovery_config;
  for (const DiscoveryServer& s : list) {
    eprosima::fastrtps::rtps::RemoteServerAttributes remote;
    remote.ReadguidPrefix(s.guid_prefix.c_str());
    Locator_t l;
    IPLocator::setIPv4(l, s.ip);
    l.port = static_cast<uint32_t>(s.port);
    remote.metatrafficUnicastLocatorList.push_back(l);
    d.m_DiscoveryServers.push_back(remote);
  }
  d.discoveryProtocol = eprosima::fastrtps::rtps::DiscoveryProtocol_t::CLIENT;
  // The client pings its servers every 450 ms by default, which alone made a 6-agent swarm 3x slower
  // to get ready than with simple discovery (bench/discovery_bench.py).
  d.discoveryServer_client_syncperiod = eprosima::fastrtps::Duration_t(0, 50'000'000);
  qos.wire_protocol().builtin.initialPeersList.clear();
}

}  // namespace

void load_profiles(const DdsConfig& cfg) {
  static std::once_flag once;
  std::string error;
  std::call_once(once, [&] {
    // An environment override names another profiles file: FASTDDS_DEFAULT_PROFILES_FILE (the name since
    // Fast DDS 2.10, which compose uses) or FASTRTPS_DEFAULT_PROFILES_FILE (2.9's own).  Fast DDS 2.9
    // reads neither before get_participant_qos_from_profile, so hfc loads the file itself.
    std::string file = cfg.profiles_file, source = "dds.profiles";
    for (const char* name : {"FASTRTPS_DEFAULT_PROFILES_FILE", "FASTDDS_DEFAULT_PROFILES_FILE"})
      if (const char* env = std::getenv(name); env && *env) {
        file = env;
        source = name;
      }
    if (factory()->load_XML_profiles_file(file) != ReturnCode_t::RETCODE_OK)
      error = file + " (" + source + "): Fast DDS cannot load this XML profiles file";
    // Intra-process delivery of user data, whatever a profiles file says (docs/dds.md): in an agent
    // container (hfc_agent --uavs) a write runs the readers' listeners of the process's other participants
    // in the writer's thread.  That is safe because every agent writes its error and command under its
    // own mutex and its listener only try-locks that mutex (an OwnedMutex: the writer's own listener,
    // reached again through a cycle of the graph, fails its try_lock too), and pays: the 100-UAV circle
    // in containers of 25 on UDP ran at 246-263 steps/s against 7-8 over the socket, SHM was unchanged
    // (409-439 against 412-417; docs/benchmarks.md).  Discovery still goes over the transport.  With DDS
    // Security it stays off: the secure runs are measured and tested with every sample on the wire.
    eprosima::fastrtps::LibrarySettingsAttributes library;
    library.intraprocess_delivery = security_dir(cfg).empty() ? eprosima::fastrtps::INTRAPROCESS_USER_DATA_ONLY
                                                              : eprosima::fastrtps::INTRAPROCESS_OFF;
    eprosima::fastrtps::xmlparser::XMLProfileManager::library_settings(library);
  });
  if (!error.empty()) throw std::runtime_error(error);
}

std::string participant_profile(const DdsConfig& cfg) { return "hfc_" + cfg.transport; }

std::string bound_address(const DdsConfig& cfg) { return env_or("HFC_DDS_ADDRESS", cfg.address); }

std::string security_dir(const DdsConfig& cfg) { return hfc::security_dir(std::getenv(kSecurityEnv), cfg.security); }

bool batched_lockstep(const DdsConfig& cfg) {
  if (cfg.batched_lockstep && !security_dir(cfg).empty())
    throw std::runtime_error(std::string("dds.batched_lockstep ") + kBatchedNeedsNoSecurity + "; " + kSecurityEnv +
                             " names credentials");
  return cfg.batched_lockstep;
}

bool interface_up(const DdsConfig& cfg) {
  if (cfg.transport != "udp") return true;
  const std::string address = bound_address(cfg);
  ifaddrs* list = nullptr;
  if (getifaddrs(&list) != 0) return true;  // cannot tell: let Fast DDS try
  bool up = false;
  for (const ifaddrs* a = list; a && !up; a = a->ifa_next) {
    if (!a->ifa_addr || a->ifa_addr->sa_family != AF_INET) continue;
    char text[INET_ADDRSTRLEN] = {};
    inet_ntop(AF_INET, &reinterpret_cast<const sockaddr_in*>(a->ifa_addr)->sin_addr, text, sizeof text);
    up = address == text && (a->ifa_flags & IFF_UP) && (a->ifa_flags & IFF_RUNNING);
  }
  freeifaddrs(list);
  return up;
}

Participant::Participant(const DdsConfig& cfg, int swarm_size, const std::string& name)
    : profile_(participant_profile(cfg)) {
  if (!interface_up(cfg))
    throw std::runtime_error("no interface that is up carries " + bound_address(cfg) + " (dds.address / HFC_DDS_ADDRESS): "
                             "a participant created now would never communicate");
  load_profiles(cfg);
  fdds::DomainParticipantQos qos;
  if (factory()->get_participant_qos_from_profile(profile_, qos) != ReturnCode_t::RETCODE_OK)
    throw std::runtime_error("DDS participant profile '" + profile_ + "' is not defined (profiles: " +
                             cfg.profiles_file + ")");
  if (const std::string why = loopback_problem(qos); !why.empty())
    throw std::runtime_error("DDS participant profile '" + profile_ + "' refused: " + why +
                             "; hfc only runs on loopback or shared memory");
  // Unicast discovery tries maxInitialPeersRange ports per peer address; with more participants on a
  // host than that, pairs silently never match.
  std::vector<std::string> peers;
  if (const char* env = std::getenv("HFC_DDS_PEERS"); env && *env) {
    std::string item;
    for (const char* c = env;; ++c) {
      if (*c == ',' || *c == '\0') {
        if (!item.empty()) peers.push_back(item);
        item.clear();
        if (*c == '\0') break;
      } else if (*c != ' ') {
        item += *c;
      }
    }
  }
  place(qos, bound_address(cfg), peers);
  if (const std::string servers = env_or("ROS_DISCOVERY_SERVER", cfg.discovery_server); !servers.empty()) {
    if (qos.transport().user_transports.empty() ||
        !std::dynamic_pointer_cast<UDPv4TransportDescriptor>(qos.transport().user_transports.front()))
      throw std::runtime_error("a discovery server (dds.discovery_server / ROS_DISCOVERY_SERVER) needs transport udp");
    if (!peers.empty()) throw std::runtime_error("HFC_DDS_PEERS and a discovery server exclude each other");
    make_client(qos, servers);
  }
  if (const std::string why = loopback_problem(qos); !why.empty())
    throw std::runtime_error("DDS participant profile '" + profile_ + "' refused after placing it: " + why);
  const uint32_t range = static_cast<uint32_t>(2 * swarm_size + 8);
  for (const auto& t : qos.transport().user_transports)
    if (auto udp = std::dynamic_pointer_cast<UDPv4TransportDescriptor>(t))
      udp->maxInitialPeersRange = std::max(udp->maxInitialPeersRange, range);
  qos.name(name);
  // Send buffers that grow on demand: Fast DDS 2.9.1 preallocates 2 + one per receive thread and makes
  // any further sender wait for one.  100 agents of one container sharing this participant then all
  // waited in SendBuffersManager::get_buffer after the first step, for good (seen with gdb).
  qos.allocation().send_buffers.dynamic = true;
  // One participant at a time per process (an agent container makes several, in threads): an SHM
  // participant id is chosen as one whose port files do not exist yet, and they exist once it is created.
  static std::mutex creating;
  std::lock_guard<std::mutex> one_at_a_time(creating);
  if (cfg.transport == "shm" && qos.wire_protocol().participant_id < 0) {
    // Never reopen an SHM port another process may still hold a stale mapping of (common/shm_ports.hpp).
    // HFC_SHM_PARTICIPANT_ID=auto leaves the choice to Fast DDS, a number forces one (diagnostics).
    const std::string forced = env_or("HFC_SHM_PARTICIPANT_ID", "");
    const auto& pp = qos.wire_protocol().port;
    const RtpsPorts ports{pp.portBase, pp.domainIDGain, pp.participantIDGain, pp.offsetd1, pp.offsetd3};
    int id = -1;
    if (!forced.empty() && forced != "auto") {
      char* end = nullptr;
      const long n = std::strtol(forced.c_str(), &end, 10);
      if (*end != '\0' || end == forced.c_str() || n < 0 || n >= max_participant_ids(ports))
        throw std::runtime_error("HFC_SHM_PARTICIPANT_ID: must be auto or a participant id in 0.." +
                                 std::to_string(max_participant_ids(ports) - 1) + ", got '" + forced + "'");
      id = static_cast<int>(n);
    } else if (forced.empty()) {
      id = unused_participant_id(ports, cfg.domain, [](std::uint32_t port) {
        struct stat st {};
        for (const std::string& f : shm_port_files(port))
          if (stat(("/dev/shm/" + f).c_str(), &st) == 0) return true;
        return false;
      });
    }
    if (id >= 0) qos.wire_protocol().participant_id = id;  // else Fast DDS picks one, as before
  }
  const auto& lease = qos.wire_protocol().builtin.discovery_config.leaseDuration;
  lease_ = static_cast<double>(lease.seconds) + 1e-9 * static_cast<double>(lease.nanosec);
  const std::string security = security_dir(cfg);
  if (!security.empty()) {
    if (cfg.transport != "udp") throw std::runtime_error(std::string("DDS Security (HFC_DDS_SECURITY) ") + kSecurityNeedsUdp);
    enable_security(qos, credentials(security, name));
  }
  participant_ = factory()->create_participant(static_cast<fdds::DomainId_t>(cfg.domain), qos);
  if (!participant_ && !security.empty()) {
    // Fast DDS 2.9.1 gives the reason only to a security logging plugin, which its Debian build does not
    // write: name the checks that find it.
    const std::string own = security + "/" + name;
    throw std::runtime_error("DDS Security refused participant '" + name + "' with the credentials in " + own +
                             ": a certificate expired or not signed by " + security + "/ca.pem, a document whose "
                             "signature fails, or permissions that do not grant '" + name + "' this domain (check: "
                             "openssl verify -CAfile " + security + "/ca.pem " + own + "/cert.pem; openssl smime "
                             "-verify -CAfile " + security + "/ca.pem -in " + own + "/permissions.p7s)");
  }
  if (!participant_)
    throw std::runtime_error("cannot create the DDS participant '" + name + "' (profile " + profile_ + ", domain " +
                             std::to_string(cfg.domain) + ")");
  secure_ = !security.empty();
  publisher_ = participant_->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
  subscriber_ = participant_->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  if (!publisher_ || !subscriber_) throw std::runtime_error("cannot create the DDS publisher/subscriber");
}

Participant::~Participant() { close(); }

void Participant::close() {
  if (!participant_) return;
  participant_->delete_contained_entities();
  factory()->delete_participant(participant_);
  participant_ = nullptr;
  publisher_ = nullptr;
  subscriber_ = nullptr;
  topics_.clear();
}

void Participant::remove(fdds::DataReader* reader) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (participant_ && reader) subscriber_->delete_datareader(reader);
}

void Participant::remove(fdds::DataWriter* writer) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (participant_ && writer) publisher_->delete_datawriter(writer);
}

fdds::Topic* Participant::topic(const std::string& name, const std::string& type) {
  auto it = topics_.find(name);
  if (it != topics_.end()) return it->second;
  fdds::Topic* t = participant_->create_topic(name, type, fdds::TOPIC_QOS_DEFAULT);
  if (!t) throw std::runtime_error("cannot create DDS topic " + name + " of type " + type);
  topics_.emplace(name, t);
  return t;
}

fdds::DataWriter* Participant::make_writer(const std::string& topic_name, const std::string& type,
                                           const std::string& profile, fdds::DataWriterListener* listener) {
  std::lock_guard<std::mutex> lock(mutex_);
  fdds::DataWriter* w = publisher_->create_datawriter_with_profile(topic(topic_name, type), profile, listener);
  if (!w && secure_)
    throw std::runtime_error("cannot create a DDS writer on " + topic_name + ": DDS Security's permissions of this "
                             "participant do not allow it to publish there");
  if (!w) throw std::runtime_error("cannot create a DDS writer on " + topic_name + " with profile " + profile);
  return w;
}

fdds::DataReader* Participant::make_reader(const std::string& topic_name, const std::string& type,
                                           const std::string& profile, fdds::DataReaderListener* listener) {
  std::lock_guard<std::mutex> lock(mutex_);
  fdds::DataReader* r = subscriber_->create_datareader_with_profile(topic(topic_name, type), profile, listener);
  if (!r && secure_)
    throw std::runtime_error("cannot create a DDS reader on " + topic_name + ": DDS Security's permissions of this "
                             "participant do not allow it to subscribe there");
  if (!r) throw std::runtime_error("cannot create a DDS reader on " + topic_name + " with profile " + profile);
  return r;
}

}  // namespace hfc::dds
