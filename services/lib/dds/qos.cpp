#include "dds/qos.h"

namespace bionic::dds {
namespace {

using eprosima::fastdds::dds::DataReaderQos;
using eprosima::fastdds::dds::DataWriterQos;
using eprosima::fastrtps::Duration_t;
namespace f = eprosima::fastdds::dds;

// The shape of a topic's history, shared by its writer and its readers.
struct Profile {
  int max_instances;
  int writer_depth;         // samples per instance a writer keeps for late joiners
  bool liveliness = false;  // assert liveliness with a short lease (AgentState)
  bool paced = false;       // replace a sample only once every reader has it (IsPaced)
  int reader_depth = 1;     // samples per instance a reader that wants the latest keeps
  // Keep-all up to writer_depth per instance: a sample goes from the writer's history only
  // once every reader acknowledged it, and a write beyond is refused at once. Paced topics
  // have it too.
  bool keep_unacknowledged = false;
};

// Why each topic has the profile it has:
// - SessionConfig, MapEstimate, ServiceStatus are "state": only the newest sample of a key
//   matters, and a late joiner must get it at once, so transient-local keep-last 1.
// - Measurement is the "log": each reading is its own instance (key: session, measurement id),
//   so keep-last 1 per instance keeps every reading while a retry of the same id replaces it.
//   Transient-local lets a restarted kriging service or recorder receive every reading the
//   gateway or a simulated agent has published.
// - AgentState is "presence": newest position per agent, plus a 3 s liveliness lease so the
//   planner notices an agent whose process died within a few seconds.
// - SessionConfig and MapEstimate are also paced (IsPaced in qos.h): their samples can be
//   megabytes, and a writer must not drop one that a reader holds only part of.
// - MapPatch is a "stream": each patch applies to the one before it, so a reader keeps as many
//   as the writer does and takes them in order; a late joiner gets the last ones with the full
//   map they start from. A patch of thousands of cells travels in fragments, so, as for the
//   paced topics, the writer lets a patch go only once every reader has it (keep-all of 32);
//   it is not paced itself: the next patch goes at once, and one beyond 32 unacknowledged ones
//   is refused (readers then wait for the full map).
// - GoalAssignment is a "journal": the planner keeps every goal per agent so a restarted
//   recorder receives the goals it missed; agents and the gateway keep only the latest.
Profile ProfileFor(TopicId topic) {
  switch (topic) {
    case TopicId::kSessionConfig:
      return {kMaxSessions, 1, false, true, 1, true};
    case TopicId::kMeasurement:
      return {kMaxReadingsPerEntity, 1};
    case TopicId::kAgentState:
      return {kMaxAgentInstances, 1, true};
    case TopicId::kMapEstimate:
      return {kMaxSessions, 1, false, true, 1, true};
    case TopicId::kMapPatch:
      return {kMaxSessions, kMapPatchDepth, false, false, kMapPatchDepth, true};
    case TopicId::kGoalAssignment:
      return {kMaxAgentInstances, kGoalJournalDepth};
    case TopicId::kServiceStatus:
      return {kMaxSessions, 1};
  }
  return {kMaxSessions, 1};
}

// AgentState liveliness: a dead writer is noticed after about one lease. MANUAL_BY_TOPIC, not
// AUTOMATIC: in Fast DDS 2.9 any live AUTOMATIC writer of another process keeps every
// AUTOMATIC writer of the same kind alive (eProsima/Fast-DDS#4373, fixed in 2.10+ by #4501),
// so a killed agent would only be noticed at the participant lease. Writers of AgentState
// assert liveliness by writing, or with Writer::AssertLiveliness at least once a second.
const Duration_t kLivelinessLease{3, 0};
const Duration_t kLivelinessAnnouncement{1, 0};
// Reliable writers announce what they hold every 100 ms (Fast DDS default: 3 s), so a lost
// fragment of a map or a reading is repaired quickly and wait_for_acknowledgments returns in
// tens of milliseconds.
const Duration_t kHeartbeatPeriod{0, 100000000};
// A paced writer's next sample waits for the acknowledgment of its previous one, and readers
// acknowledge when a heartbeat asks (Fast DDS piggybacks one on a sample only past its send
// buffer, about 200 KB). At 5 ms a held map waits a few milliseconds for that question.
const Duration_t kPacedHeartbeatPeriod{0, 5000000};

}  // namespace

bool IsPaced(TopicId topic) { return ProfileFor(topic).paced; }

DataWriterQos WriterQosFor(TopicId topic) {
  const Profile profile = ProfileFor(topic);
  DataWriterQos qos = f::DATAWRITER_QOS_DEFAULT;
  qos.reliability().kind = f::RELIABLE_RELIABILITY_QOS;
  qos.durability().kind = f::TRANSIENT_LOCAL_DURABILITY_QOS;
  // Keep-all with one sample per instance: Fast DDS then replaces an instance's sample only
  // after every matched reader acknowledged it. Writer::Write asks for that acknowledgment
  // first and holds the sample while it is missing; the zero blocking time makes a write that
  // slips past that check refused at once (RETCODE_TIMEOUT) rather than blocking the caller.
  qos.history().kind =
      profile.keep_unacknowledged ? f::KEEP_ALL_HISTORY_QOS : f::KEEP_LAST_HISTORY_QOS;
  if (profile.keep_unacknowledged) qos.reliability().max_blocking_time = Duration_t(0, 0);
  qos.history().depth = profile.writer_depth;
  qos.resource_limits().max_instances = profile.max_instances;
  qos.resource_limits().max_samples_per_instance = profile.writer_depth;
  qos.resource_limits().max_samples = profile.max_instances * profile.writer_depth;
  qos.resource_limits().allocated_samples = 16;
  qos.endpoint().history_memory_policy =
      eprosima::fastrtps::rtps::PREALLOCATED_WITH_REALLOC_MEMORY_MODE;
  qos.reliable_writer_qos().times.heartbeatPeriod =
      profile.paced ? kPacedHeartbeatPeriod : kHeartbeatPeriod;
  if (profile.liveliness) {
    qos.liveliness().kind = f::MANUAL_BY_TOPIC_LIVELINESS_QOS;
    qos.liveliness().lease_duration = kLivelinessLease;
    qos.liveliness().announcement_period = kLivelinessAnnouncement;
  }
  return qos;
}

DataReaderQos ReaderQosFor(TopicId topic, ReaderRole role) {
  const Profile profile = ProfileFor(topic);
  DataReaderQos qos = f::DATAREADER_QOS_DEFAULT;
  qos.reliability().kind = f::RELIABLE_RELIABILITY_QOS;
  qos.durability().kind = f::TRANSIENT_LOCAL_DURABILITY_QOS;
  const int depth = role == ReaderRole::kArchive ? profile.writer_depth : profile.reader_depth;
  qos.history().kind =
      role == ReaderRole::kArchive ? f::KEEP_ALL_HISTORY_QOS : f::KEEP_LAST_HISTORY_QOS;
  qos.history().depth = depth;
  qos.resource_limits().max_instances = profile.max_instances;
  qos.resource_limits().max_samples_per_instance = depth;
  qos.resource_limits().max_samples = profile.max_instances * depth;
  qos.resource_limits().allocated_samples = 16;
  qos.endpoint().history_memory_policy =
      eprosima::fastrtps::rtps::PREALLOCATED_WITH_REALLOC_MEMORY_MODE;
  if (profile.paced) qos.reliable_reader_qos().times.heartbeatResponseDelay = Duration_t(0, 0);
  if (profile.liveliness) {
    qos.liveliness().kind = f::MANUAL_BY_TOPIC_LIVELINESS_QOS;
    qos.liveliness().lease_duration = kLivelinessLease;
  }
  return qos;
}

}  // namespace bionic::dds
