#include "dds/participant.h"

#include <cstdio>
#include <memory>

#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>
#include <fastdds/rtps/transport/test_UDPv4TransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>
#include <fastrtps/xmlparser/XMLProfileManager.h>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>

#include "core/log.h"

namespace bionic::dds {

namespace f = eprosima::fastdds::dds;
using eprosima::fastrtps::Duration_t;
using eprosima::fastrtps::types::ReturnCode_t;

std::string GuidToString(const eprosima::fastrtps::rtps::GUID_t& guid) {
  std::string out;
  char buffer[4];
  for (auto byte : guid.guidPrefix.value) {
    std::snprintf(buffer, sizeof buffer, "%02x", byte);
    out += buffer;
  }
  out += '.';
  for (auto byte : guid.entityId.value) {
    std::snprintf(buffer, sizeof buffer, "%02x", byte);
    out += buffer;
  }
  return out;
}

SampleMeta MetaFrom(const f::SampleInfo& info) {
  SampleMeta meta;
  meta.valid_data = info.valid_data;
  meta.instance_alive = info.instance_state == f::ALIVE_INSTANCE_STATE;
  meta.disposed = info.instance_state == f::NOT_ALIVE_DISPOSED_INSTANCE_STATE;
  meta.source_unix_ns = static_cast<int64_t>(info.source_timestamp.to_ns());
  meta.reception_unix_ns = static_cast<int64_t>(info.reception_timestamp.to_ns());
  meta.writer_guid = GuidToString(info.sample_identity.writer_guid());
  for (size_t i = 0; i < meta.instance.size(); ++i)
    meta.instance[i] = info.instance_handle.value[i];
  return meta;
}

Status RetcodeToStatus(const ReturnCode_t& code, const char* what) {
  if (code == ReturnCode_t::RETCODE_OK) return Status::Ok();
  if (code == ReturnCode_t::RETCODE_TIMEOUT) {
    return Status::DeadlineExceeded(std::string(what) + " timed out");
  }
  return Status::Internal(std::string(what) + " failed with DDS return code " +
                          std::to_string(code()));
}

namespace {

constexpr uint32_t kSocketBufferBytes = 4u << 20;

// Transports for localhost_only: UDPv4 restricted to the loopback interface, plus shared
// memory for bulk data between processes on this host; with drop_fragments_percent, Fast DDS's
// lossy test UDPv4 transport alone. Discovery is unicast to 127.0.0.1 because the loopback
// interface carries no multicast.
void ConfigureLocalhostTransports(const DdsOptions& options, f::DomainParticipantQos* qos) {
  qos->transport().use_builtin_transports = false;
  const auto on_loopback = [&options](eprosima::fastdds::rtps::SocketTransportDescriptor& udp) {
    udp.interfaceWhiteList.push_back("127.0.0.1");
    udp.maxInitialPeersRange = static_cast<uint32_t>(options.max_local_participants);
    // A map of a big grid is megabytes of fragments in one burst; at the system default
    // (208 KiB on Debian) the receiver's socket drops most of them and the writer repairs them
    // round after round, holding up the small samples behind them. The kernel caps these at
    // net.core.rmem_max and wmem_max (docs/deploy.md).
    udp.receiveBufferSize = kSocketBufferBytes;
    udp.sendBufferSize = kSocketBufferBytes;
  };
  if (options.drop_fragments_percent > 0) {
    auto lossy = std::make_shared<eprosima::fastdds::rtps::test_UDPv4TransportDescriptor>();
    lossy->dropDataFragMessagesPercentage = static_cast<uint8_t>(options.drop_fragments_percent);
    on_loopback(*lossy);
    qos->transport().user_transports.push_back(lossy);
    // Participants of one process would otherwise hand samples over in memory, past the loss.
    eprosima::fastrtps::LibrarySettingsAttributes library;
    library.intraprocess_delivery = eprosima::fastrtps::INTRAPROCESS_OFF;
    eprosima::fastrtps::xmlparser::XMLProfileManager::library_settings(library);
  } else {
    auto udp = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>();
    on_loopback(*udp);
    qos->transport().user_transports.push_back(
        std::make_shared<eprosima::fastdds::rtps::SharedMemTransportDescriptor>());
    qos->transport().user_transports.push_back(udp);
  }

  eprosima::fastrtps::rtps::Locator_t peer;
  eprosima::fastrtps::rtps::IPLocator::setIPv4(peer, 127, 0, 0, 1);
  peer.kind = LOCATOR_KIND_UDPv4;
  auto& builtin = qos->wire_protocol().builtin;
  builtin.initialPeersList.clear();
  builtin.initialPeersList.push_back(peer);
  builtin.metatrafficMulticastLocatorList.clear();
  eprosima::fastrtps::rtps::Locator_t unicast;
  eprosima::fastrtps::rtps::IPLocator::setIPv4(unicast, 127, 0, 0, 1);
  unicast.kind = LOCATOR_KIND_UDPv4;
  builtin.metatrafficUnicastLocatorList.clear();
  builtin.metatrafficUnicastLocatorList.push_back(unicast);
  qos->wire_protocol().default_unicast_locator_list.clear();
  qos->wire_protocol().default_unicast_locator_list.push_back(unicast);
}

void ConfigureFastDiscovery(f::DomainParticipantQos* qos) {
  auto& discovery = qos->wire_protocol().builtin.discovery_config;
  discovery.initial_announcements.count = 10;
  discovery.initial_announcements.period = Duration_t(0, 50000000);
  discovery.leaseDuration_announcementperiod = Duration_t(1, 0);
  discovery.leaseDuration = Duration_t(10, 0);
}

}  // namespace

StatusOr<std::unique_ptr<Participant>> Participant::Create(const DdsOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) return Status::InvalidArgument(error);

  f::DomainParticipantFactory* factory = f::DomainParticipantFactory::get_instance();
  f::DomainParticipantQos qos;
  if (!options.profiles_file.empty() &&
      factory->load_XML_profiles_file(options.profiles_file) != ReturnCode_t::RETCODE_OK) {
    return Status::InvalidArgument("Fast DDS could not load profiles from " +
                                   options.profiles_file);
  }
  // Loading a file only registers its profiles: in Fast DDS 2.9 it is load_profiles() that makes
  // the default participant profile (is_default_profile="true") the default QoS asked for next.
  factory->load_profiles();
  factory->get_default_participant_qos(qos);
  qos.name(options.participant_name);
  // The builtin UDP transport's sockets, as the loopback one's below, unless a profile chose.
  if (qos.transport().listen_socket_buffer_size == 0) {
    qos.transport().listen_socket_buffer_size = kSocketBufferBytes;
  }
  if (qos.transport().send_socket_buffer_size == 0) {
    qos.transport().send_socket_buffer_size = kSocketBufferBytes;
  }
  if (options.localhost_only) ConfigureLocalhostTransports(options, &qos);
  if (options.fast_discovery) ConfigureFastDiscovery(&qos);

  std::unique_ptr<Participant> self(new Participant(options));
  self->participant_ =
      factory->create_participant(static_cast<f::DomainId_t>(options.domain_id), qos);
  if (self->participant_ == nullptr) {
    return Status::Unavailable("could not create a DDS participant on domain " +
                               std::to_string(options.domain_id));
  }
  self->publisher_ = self->participant_->create_publisher(f::PUBLISHER_QOS_DEFAULT);
  self->subscriber_ = self->participant_->create_subscriber(f::SUBSCRIBER_QOS_DEFAULT);
  if (self->publisher_ == nullptr || self->subscriber_ == nullptr) {
    return Status::Internal("could not create the DDS publisher or subscriber");
  }
  BIONIC_LOG(Debug) << "DDS participant " << options.participant_name << " on domain "
                    << options.domain_id << (options.localhost_only ? " (localhost only)" : "");
  return self;
}

Participant::~Participant() {
  if (participant_ == nullptr) return;
  participant_->delete_contained_entities();
  f::DomainParticipantFactory::get_instance()->delete_participant(participant_);
}

f::DomainParticipantQos Participant::qos() const { return participant_->get_qos(); }

std::string Participant::guid_prefix() const {
  return GuidToString(participant_->guid()).substr(0, 24);
}

void Participant::DeleteWriter(f::DataWriter* writer) {
  if (writer != nullptr) publisher_->delete_datawriter(writer);
}

void Participant::DeleteReader(f::DataReader* reader) {
  if (reader != nullptr) subscriber_->delete_datareader(reader);
}

StatusOr<f::Topic*> Participant::TopicFor(TopicId id,
                                          const std::function<f::TopicDataType*()>& make_type) {
  MutexLock lock(&topics_mutex_);
  auto found = topics_.find(id);
  if (found != topics_.end()) return found->second;
  f::TypeSupport type(make_type());
  if (type.register_type(participant_) != ReturnCode_t::RETCODE_OK) {
    return Status::Internal(std::string("could not register the type of ") + InfoFor(id).name);
  }
  f::Topic* topic =
      participant_->create_topic(InfoFor(id).name, type.get_type_name(), f::TOPIC_QOS_DEFAULT);
  if (topic == nullptr) {
    return Status::Internal(std::string("could not create topic ") + InfoFor(id).name);
  }
  topics_[id] = topic;
  return topic;
}

}  // namespace bionic::dds
