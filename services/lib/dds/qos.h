// QoS profiles, defined once per topic. Entities are never created with QoS numbers written
// at the call site; they ask for their topic's profile here. Participant::CreateWriter and
// CreateReader (participant.h) are the only callers, so a process only chooses a ReaderRole:
//
//   auto archive = participant->CreateReader<msg::GoalAssignment>(ReaderRole::kArchive);
//
// Every profile is reliable and transient-local, so a reader that joins late receives what the
// writers still hold. qos.cpp says why each topic has its history depth, its instance limit and
// (AgentState) its liveliness lease. DDS matches a reader with a writer only when their
// reliability, durability and liveliness are compatible, so a change there must reach every
// process on the domain.
#pragma once

#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>

#include "dds/topics.h"

namespace bionic::dds {

// Resource limits. Fast DDS's defaults (10 instances) silently drop writes for the 11th agent;
// these are sized for the largest deployment the project supports. Each is the instance limit
// of a writer's and a reader's history; the gateway's admission bounds (gateway/registry.h)
// stay below them, so that what it accepted can always be published.
// Sessions per system: the instance limit of SessionConfig and MapEstimate, and also of
// ServiceStatus, whose instances are service processes.
inline constexpr int kMaxSessions = 256;
// Agents per session. No QoS uses it: the gateway's per-session bound and the tests follow it.
inline constexpr int kMaxAgentsPerSession = 256;
inline constexpr int kMaxAgentInstances = 4096;       // (session, agent) pairs per entity
inline constexpr int kMaxReadingsPerEntity = 500000;  // readings one writer/reader can hold
inline constexpr int kGoalJournalDepth = 4096;        // goals kept per agent by the planner
inline constexpr int kMapPatchDepth = 32;             // map patches kept per session

// What a reader wants of its topic's history: the history depth its QoS gets.
enum class ReaderRole {
  kLatest,   // wants the newest sample of each instance (services, gateway, agents)
  kArchive,  // wants every sample a writer still holds (the recorder)
};

// Whether a writer of `topic` replaces an instance's sample only once every matched reader has
// acknowledged it. True for SessionConfig and MapEstimate, whose samples (a large field's
// obstacles, a large map) exceed one UDP datagram and travel in fragments. Fast DDS 2.9 can
// abort a reader that holds part of a fragmented sample when the writer drops that sample for
// a newer one (a GAP whose bitmap names it leaves the part in the reader's history, outside
// every instance: DataReaderHistory.cpp:822). A paced writer never drops a sample a reader
// lacks, so no reader is ever left holding part of one. Writer::Write holds a sample back
// while its instance's previous one is unacknowledged (participant.h).
bool IsPaced(TopicId topic);

// The QoS of every writer of `topic`: reliable, transient-local, 100 ms heartbeats; keep-last
// at the topic's depth, or for a paced topic keep-all of one sample per instance with no
// blocking (a write that would replace an unacknowledged sample is refused with a timeout at
// once); for AgentState a manual-by-topic liveliness lease of 3 s.
eprosima::fastdds::dds::DataWriterQos WriterQosFor(TopicId topic);
// The QoS of a reader of `topic`: reliable, transient-local, the same instance limit and lease
// as the writers; keep-last 1 for kLatest, keep-all up to the writers' depth for kArchive.
eprosima::fastdds::dds::DataReaderQos ReaderQosFor(TopicId topic, ReaderRole role);

}  // namespace bionic::dds
