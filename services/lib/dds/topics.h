// The topics of the system: one name, one type and one QoS profile each. docs/architecture.md
// carries the same table; `bionic topics` prints it from here.
#pragma once

#include <string>
#include <vector>

#include <bionic/msg/AgentState.h>
#include <bionic/msg/AgentStatePubSubTypes.h>
#include <bionic/msg/GoalAssignment.h>
#include <bionic/msg/GoalAssignmentPubSubTypes.h>
#include <bionic/msg/MapEstimate.h>
#include <bionic/msg/MapEstimatePubSubTypes.h>
#include <bionic/msg/Measurement.h>
#include <bionic/msg/MeasurementPubSubTypes.h>
#include <bionic/msg/ServiceStatus.h>
#include <bionic/msg/ServiceStatusPubSubTypes.h>
#include <bionic/msg/SessionConfig.h>
#include <bionic/msg/SessionConfigPubSubTypes.h>

namespace bionic::dds {

enum class TopicId {
  kSessionConfig,
  kMeasurement,
  kAgentState,
  kMapEstimate,
  kGoalAssignment,
  kServiceStatus,
};

struct TopicInfo {
  TopicId id;
  const char* name;  // DDS topic name
  const char* key;   // key fields, for people
  const char* qos;   // QoS profile, for people (qos.cpp is the definition)
  const char* writers;
  const char* readers;
};

const std::vector<TopicInfo>& AllTopics();
const TopicInfo& InfoFor(TopicId id);

// Binds a generated message type to its topic.
template <typename T>
struct TopicTraits;

#define BIONIC_TOPIC_TRAITS(Type, Id)           \
  template <>                                   \
  struct TopicTraits<msg::Type> {               \
    using PubSubType = msg::Type##PubSubType;   \
    static constexpr TopicId kId = TopicId::Id; \
  }

BIONIC_TOPIC_TRAITS(SessionConfig, kSessionConfig);
BIONIC_TOPIC_TRAITS(Measurement, kMeasurement);
BIONIC_TOPIC_TRAITS(AgentState, kAgentState);
BIONIC_TOPIC_TRAITS(MapEstimate, kMapEstimate);
BIONIC_TOPIC_TRAITS(GoalAssignment, kGoalAssignment);
BIONIC_TOPIC_TRAITS(ServiceStatus, kServiceStatus);

#undef BIONIC_TOPIC_TRAITS

}  // namespace bionic::dds
