// The topics of the system: one name, one type and one QoS profile each. Every message between
// the services travels on one of these seven topics, and this header is where a type is bound to
// its topic: code never spells a topic name or picks a QoS itself.
//
//   SessionConfig   a session: its field, grid, strategy and agents (from the gateway)
//   Measurement     one reading at one place (from a phone through the gateway, or a simagent)
//   AgentState      where each person is, and whether their phone is alive
//   MapEstimate     the kriged value and variance of a session (from kriging)
//   MapPatch        the cells of a session's map that changed since its previous version
//   GoalAssignment  each person's next measurement spot (from the planner)
//   ServiceStatus   each service's heartbeat and counters
//
// AllTopics() says who writes and reads each one.
//
// To publish or read a type, ask a Participant for a Writer<T> or Reader<T> (participant.h); the
// TopicTraits below give it the topic, and qos.h the profile:
//
//   auto writer = participant->CreateWriter<msg::Measurement>();   // "bionic/Measurement"
//
// A new topic needs an IDL type (idl/), a TopicId, a row in AllTopics() (topics.cpp, with its
// key, profile and who writes and reads it), a profile in qos.cpp and a BIONIC_TOPIC_TRAITS line.
// docs/architecture.md carries the same table; `bionic topics` prints it from here.
#pragma once

#include <string>
#include <vector>

#include <bionic/msg/AgentState.h>
#include <bionic/msg/AgentStatePubSubTypes.h>
#include <bionic/msg/GoalAssignment.h>
#include <bionic/msg/GoalAssignmentPubSubTypes.h>
#include <bionic/msg/MapEstimate.h>
#include <bionic/msg/MapEstimatePubSubTypes.h>
#include <bionic/msg/MapPatch.h>
#include <bionic/msg/MapPatchPubSubTypes.h>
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
  kMapPatch,
  kGoalAssignment,
  kServiceStatus,
};

// A topic as people read it: the strings `bionic topics` and the docs show.
struct TopicInfo {
  TopicId id;
  const char* name;     // DDS topic name
  const char* key;      // key fields, for people
  const char* qos;      // QoS profile, for people (qos.cpp is the definition)
  const char* writers;  // the processes that publish it
  const char* readers;  // the processes that subscribe to it
};

// Every topic, in TopicId order.
const std::vector<TopicInfo>& AllTopics();
// The row of `id`; every TopicId has one.
const TopicInfo& InfoFor(TopicId id);

// Binds a generated message type to its topic: TopicTraits<T>::kId is T's topic, and
// PubSubType the type support fastddsgen generated for it. Only the seven types below have one,
// so writing another type does not compile.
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
BIONIC_TOPIC_TRAITS(MapPatch, kMapPatch);
BIONIC_TOPIC_TRAITS(GoalAssignment, kGoalAssignment);
BIONIC_TOPIC_TRAITS(ServiceStatus, kServiceStatus);

#undef BIONIC_TOPIC_TRAITS

}  // namespace bionic::dds
