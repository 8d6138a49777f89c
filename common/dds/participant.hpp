#pragma once
// One DDS participant of an hfc process, with its publisher and subscriber, built from the XML profiles
// named in the scenario's dds section.  The constructor refuses (throws std::runtime_error with the
// reason) any participant profile that could leave loopback: builtin transports on, a UDP transport
// without an interface whitelist, or a multicast locator.  Readers and writers are created from
// endpoint profiles by name, so QoS lives in config/dds/*.xml and not in code.  Several threads may create
// and remove endpoints at once: the agents of a container share one participant (agents/main.cpp).
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <string>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include "common/dds/dds_config.hpp"

namespace hfc::dds {

namespace fdds = eprosima::fastdds::dds;

/// Loads the scenario's profiles file once per process; FASTDDS_DEFAULT_PROFILES_FILE (or Fast DDS 2.9's
/// FASTRTPS_DEFAULT_PROFILES_FILE) names another, which must define the hfc_* profile names.
void load_profiles(const DdsConfig& cfg);

/// Participant profile for the configured transport: "hfc_shm" or "hfc_udp".
std::string participant_profile(const DdsConfig& cfg);

/// The UDP message size on loopback [bytes].  The profile's 1400 bytes split a record batch (about
/// 16 kB) into 12 DATA_FRAGs, so that across a lossy link between hosts a lost one is repaired alone;
/// on one host's loopback nothing is lost on the wire, and the batch goes as one datagram: with the
/// monitor, 3,010-3,025 steps/s against 2,699-2,724 (docs/dds.md).
inline constexpr std::uint32_t kLoopbackMessageSize = 65000;

/// The UDP address this process binds to: env HFC_DDS_ADDRESS, else dds.address.
std::string bound_address(const DdsConfig& cfg);

/// DDS Security's credentials directory: env HFC_DDS_SECURITY, else dds.security; empty: no security.
std::string security_dir(const DdsConfig& cfg);

/// dds.batched_lockstep; throws std::runtime_error when it is set and security_dir(cfg) is not empty
/// (the loader refuses dds.security with it; this catches HFC_DDS_SECURITY).
bool batched_lockstep(const DdsConfig& cfg);

/// Whether a participant could communicate now: on UDP, an interface that is up and running carries
/// bound_address(cfg).  Fast DDS 2.9 filters out a whitelisted interface that is not ("All whitelist
/// interfaces were filtered out"), and such a participant never sends or receives, even once the
/// interface comes up.  Always true on shared memory.
bool interface_up(const DdsConfig& cfg);

class Participant {
 public:
  /// swarm_size sizes the UDP maxInitialPeersRange (2N + 8); name is the participant name.
  Participant(const DdsConfig& cfg, int swarm_size, const std::string& name);
  ~Participant();
  /// Deletes every entity, then the participant.  A listener callback in progress finishes first (Fast
  /// DDS runs it holding its reader's mutex, which deleting the reader takes), so call this before the
  /// listener's own members go.  Idempotent; the destructor calls it.
  void close();
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  /// Registers type T (a fastddsgen PubSubType) once.
  template <typename T>
  void register_type() {
    std::lock_guard<std::mutex> lock(mutex_);
    fdds::TypeSupport type(new T());
    const std::string name = type.get_type_name();
    if (types_.count(name)) return;
    // Announce no TypeObject in discovery: a participant that has not registered the type (Debian's
    // fast-discovery-server 2.9.1) builds a dynamic type from it and dereferences NULL on our
    // sequence<struct> members (TypeObjectFactory::get_sequence_identifier).  Type names and the
    // TypeInformation hashes still match endpoints.
    type->auto_fill_type_object(false);
    if (type.register_type(participant_) != ReturnCode_t::RETCODE_OK)
      throw std::runtime_error("cannot register DDS type " + name);
    types_.emplace(name, type);
  }

  template <typename T>
  fdds::DataWriter* writer(const std::string& topic, const std::string& profile,
                           fdds::DataWriterListener* listener = nullptr) {
    register_type<T>();
    return make_writer(topic, T().getName(), profile, listener);
  }

  template <typename T>
  fdds::DataReader* reader(const std::string& topic, const std::string& profile,
                           fdds::DataReaderListener* listener = nullptr) {
    register_type<T>();
    return make_reader(topic, T().getName(), profile, listener);
  }

  /// Deletes one reader or writer that this participant created (its topic stays, for the others).  A
  /// listener callback in progress finishes first, as for close().  Null and after close(): nothing.
  void remove(fdds::DataReader* reader);
  void remove(fdds::DataWriter* writer);

  fdds::DomainParticipant* get() const { return participant_; }
  const std::string& profile() const { return profile_; }
  /// Whether DDS Security is on for this participant.
  bool secure() const { return secure_; }
  /// The participant lease [s]: a peer silent this long (stopped, or cut off) is dropped by the others.
  double lease() const { return lease_; }

 private:
  fdds::Topic* topic(const std::string& name, const std::string& type);
  fdds::DataWriter* make_writer(const std::string& topic, const std::string& type, const std::string& profile,
                                fdds::DataWriterListener* listener);
  fdds::DataReader* make_reader(const std::string& topic, const std::string& type, const std::string& profile,
                                fdds::DataReaderListener* listener);

  std::string profile_;
  bool secure_ = false;  ///< DDS Security on (dds.security / HFC_DDS_SECURITY)
  double lease_ = 0.0;
  fdds::DomainParticipant* participant_ = nullptr;
  fdds::Publisher* publisher_ = nullptr;
  fdds::Subscriber* subscriber_ = nullptr;
  std::mutex mutex_;  ///< guards the maps and entity creation and deletion (not close())
  std::map<std::string, fdds::TypeSupport> types_;
  std::map<std::string, fdds::Topic*> topics_;
};

}  // namespace hfc::dds
