// QoS profiles, defined once per topic. Entities are never created with QoS numbers written
// at the call site; they ask for their topic's profile here.
#pragma once

#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>

#include "dds/topics.h"

namespace bionic::dds {

// Resource limits. Fast DDS's defaults (10 instances) silently drop writes for the 11th agent;
// these are sized for the largest deployment the project supports.
inline constexpr int kMaxSessions = 256;  // concurrent sessions per system
inline constexpr int kMaxAgentsPerSession = 256;
inline constexpr int kMaxAgentInstances = 4096;       // (session, agent) pairs per entity
inline constexpr int kMaxReadingsPerEntity = 500000;  // readings one writer/reader can hold
inline constexpr int kGoalJournalDepth = 4096;        // goals kept per agent by the planner

enum class ReaderRole {
  kLatest,   // wants the newest sample of each instance (services, gateway, agents)
  kArchive,  // wants every sample a writer still holds (the recorder)
};

eprosima::fastdds::dds::DataWriterQos WriterQosFor(TopicId topic);
eprosima::fastdds::dds::DataReaderQos ReaderQosFor(TopicId topic, ReaderRole role);

}  // namespace bionic::dds
