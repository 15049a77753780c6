// A swarm strategy: how one agent's next step is chosen. The study, the live planner, the CLI,
// the gateway and the web app know strategies only through the registry below, so adding one is
// one source file under search/strategies/, one line in search/strategy_registry.cpp and its
// tests (docs/extending.md walks through it).
//
//   const StrategyInfo* info = FindStrategy("coverage");
//   StatusOr<std::unique_ptr<Strategy>> s = info->make(planner_options);
//   AgentPlan plan = (*s)->Plan(tools, &memory);      // tools: planning_tools.h
//
// A strategy object serves one planner (one study run or one live session) and is never called
// from two threads at once, so it may keep what the whole team shares (a survey design, say)
// in its own members; what belongs to one agent lives in AgentMemory.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "core/status.h"

namespace bionic::search {

// What a session or a study run uses when it names no strategy.
inline constexpr const char kDefaultStrategy[] = "sbs";

struct PlannerOptions;
struct AgentMemory;
struct AgentPlan;
class PlanningTools;

// What one agent's plans remember that only its strategy understands (AgentMemory::state).
class StrategyState {
 public:
  virtual ~StrategyState() = default;
};

class Strategy {
 public:
  virtual ~Strategy() = default;
  // The agent's next step. `tools` holds the agent, the team, the map and the shared rules
  // (goal choice, routes, the partition); `memory` is this agent's, kept between its plans.
  virtual AgentPlan Plan(PlanningTools& tools, AgentMemory* memory) = 0;
};

// A strategy as the registry lists it.
struct StrategyInfo {
  // The name the API, the wire, the store, the CLI and the study use: lower case, digits and
  // '-', at most 32 characters, never changed once sessions or study folders carry it.
  const char* name = "";
  const char* label = "";    // how tables and plots name it ("SBS", "PtP")
  const char* summary = "";  // one line for people (the dashboard's menu, `bionic study`)
  // Plans read the kriging map: the planner refuses a map that does not fit the grid.
  bool uses_map = false;
  // Plans use the SBS weights (and so the study's current-goal weight rule).
  bool uses_weights = false;
  // At most one agent (the study refuses larger teams).
  bool single_agent = false;
  // The study starts it at the grid's centre whatever the start rule.
  bool starts_at_centre = false;
  // Planned outside this project's planner (docs/extending.md): the planner publishes nothing
  // for such a session and the study cannot run it.
  bool external = false;
  // Makes the strategy for one planner, reading its own options from
  // PlannerOptions::strategy_options; a bad option is InvalidArgument naming it. Null for an
  // external strategy.
  StatusOr<std::unique_ptr<Strategy>> (*make)(const PlannerOptions& options) = nullptr;
};

// Every strategy, in registration order (which never changes for the existing ones: a study's
// random streams are derived from a strategy's position).
const std::vector<const StrategyInfo*>& Strategies();
// The strategy of that name, or null.
const StrategyInfo* FindStrategy(const std::string& name);
// The strategy of that name, or InvalidArgument listing the known names.
StatusOr<const StrategyInfo*> LookUpStrategy(const std::string& name);
// Position in Strategies(), −1 for an unknown name.
int StrategyIndex(const std::string& name);
// The names, comma separated, for messages and help texts.
std::string StrategyNameList();

}  // namespace bionic::search
