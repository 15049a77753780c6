#include "dds/topics.h"

#include <cassert>

namespace bionic::dds {

const std::vector<TopicInfo>& AllTopics() {
  // Writers and readers as the code creates them; "recorder (mirror)" is the recorder's copy of
  // what it stored, which restarted services rebuild from.
  static const std::vector<TopicInfo> topics = {
      {TopicId::kSessionConfig, "bionic/SessionConfig", "session_id",
       "state, paced: reliable, transient-local, one sample per session, replaced once every "
       "reader has it",
       "gateway, demo, replay, recorder (mirror)", "kriging, planner, simagent, recorder"},
      {TopicId::kMeasurement, "bionic/Measurement", "session_id, measurement_id",
       "log: reliable, transient-local, one instance per reading (every reading kept)",
       "gateway, simagent, replay, recorder (mirror)", "kriging, recorder, gateway, demo"},
      {TopicId::kAgentState, "bionic/AgentState", "session_id, agent_id",
       "presence: reliable, transient-local, keep-last 1, 3 s manual-by-topic liveliness lease",
       "gateway, simagent, replay", "planner, recorder"},
      {TopicId::kMapEstimate, "bionic/MapEstimate", "session_id",
       "state, paced: reliable, transient-local, one sample per session, replaced once every "
       "reader has it",
       "kriging, recorder (mirror)",
       "planner, gateway, recorder, demo, kriging (its earlier versions)"},
      {TopicId::kMapPatch, "bionic/MapPatch", "session_id",
       "stream: reliable, transient-local, a writer per session keeps its last 32 patches, "
       "readers take up to 32",
       "kriging", "planner, gateway, recorder, demo, kriging (its earlier versions)"},
      {TopicId::kGoalAssignment, "bionic/GoalAssignment", "session_id, agent_id",
       "journal: reliable, transient-local, writer keeps each agent's goals, readers the latest",
       "planner, recorder (mirror)",
       "gateway, simagent, recorder, demo, planner (its earlier goals)"},
      {TopicId::kServiceStatus, "bionic/ServiceStatus", "service_id",
       "state: reliable, transient-local, keep-last 1", "kriging, planner, recorder, gateway",
       "gateway, recorder, kriging (its peers' claims), status"},
  };
  return topics;
}

const TopicInfo& InfoFor(TopicId id) {
  for (const TopicInfo& info : AllTopics()) {
    if (info.id == id) return info;
  }
  assert(false && "every TopicId has an entry in AllTopics()");
  return AllTopics().front();
}

}  // namespace bionic::dds
