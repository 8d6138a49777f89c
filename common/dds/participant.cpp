#include "common/dds/participant.hpp"

#include <cstdlib>
#include <mutex>
#include <stdexcept>

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>

#include "common/dds/register_types.hpp"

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

}  // namespace

void load_profiles(const DdsConfig& cfg) {
  // Type objects first, once, before any participant exists: discovery threads otherwise build them
  // concurrently from remote endpoints' type information, which crashes Fast DDS 2.9's TypeObjectFactory.
  static std::once_flag types_once;
  std::call_once(types_once, [] { register_type_objects(); });
  static std::once_flag once;
  std::string error;
  std::call_once(once, [&] {
    if (const char* env = std::getenv("FASTDDS_DEFAULT_PROFILES_FILE"); env && *env) return;
    if (factory()->load_XML_profiles_file(cfg.profiles_file) != ReturnCode_t::RETCODE_OK)
      error = cfg.profiles_file + ": Fast DDS cannot load this XML profiles file";
  });
  if (!error.empty()) throw std::runtime_error(error);
}

std::string participant_profile(const DdsConfig& cfg) { return "hfc_" + cfg.transport; }

Participant::Participant(const DdsConfig& cfg, int swarm_size, const std::string& name)
    : profile_(participant_profile(cfg)) {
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
  const uint32_t range = static_cast<uint32_t>(2 * swarm_size + 8);
  for (const auto& t : qos.transport().user_transports)
    if (auto udp = std::dynamic_pointer_cast<UDPv4TransportDescriptor>(t))
      udp->maxInitialPeersRange = std::max(udp->maxInitialPeersRange, range);
  qos.name(name);
  participant_ = factory()->create_participant(static_cast<fdds::DomainId_t>(cfg.domain), qos);
  if (!participant_)
    throw std::runtime_error("cannot create the DDS participant '" + name + "' (profile " + profile_ + ", domain " +
                             std::to_string(cfg.domain) + ")");
  publisher_ = participant_->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
  subscriber_ = participant_->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  if (!publisher_ || !subscriber_) throw std::runtime_error("cannot create the DDS publisher/subscriber");
}

Participant::~Participant() {
  if (!participant_) return;
  participant_->delete_contained_entities();
  factory()->delete_participant(participant_);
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
  fdds::DataWriter* w = publisher_->create_datawriter_with_profile(topic(topic_name, type), profile, listener);
  if (!w) throw std::runtime_error("cannot create a DDS writer on " + topic_name + " with profile " + profile);
  return w;
}

fdds::DataReader* Participant::make_reader(const std::string& topic_name, const std::string& type,
                                           const std::string& profile, fdds::DataReaderListener* listener) {
  fdds::DataReader* r = subscriber_->create_datareader_with_profile(topic(topic_name, type), profile, listener);
  if (!r) throw std::runtime_error("cannot create a DDS reader on " + topic_name + " with profile " + profile);
  return r;
}

}  // namespace hfc::dds
