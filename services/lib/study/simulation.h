// One simulated run of the study: N agents map one synthetic field with one strategy, and the
// reconstruction is scored after every time step (Algorithm 1 of the paper: every agent
// samples, the map is kriged once, then every agent plans and takes one step).
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "core/status.h"
#include "fields/fbm.h"
#include "fields/obstacles.h"
#include "geostat/neighbourhood_options.h"
#include "metrics/map_metrics.h"
#include "search/goal_weight.h"
#include "search/planner.h"
#include "search/start_rule.h"

namespace bionic::study {

struct RunSpec {
  std::string strategy = search::kDefaultStrategy;  // a registered strategy
  int agents = 1;
  std::string obstacles = "none";  // a named set or file:PATH
  // Unset: the paper's weights with the current-goal weight of the study's rule for the agent
  // count (SimulationOptions::goal_weight).
  std::optional<search::SbsWeights> weights;

  search::SbsWeights EffectiveWeights(const search::GoalWeightRule& goal_weight) const;
  // A stable name, e.g. "sbs-n04-none"; also the run's folder name.
  std::string Key() const;
};

// How time passes for the agents.
enum class TimeModel {
  // Algorithm 1: every agent samples, the map is kriged once, every agent plans and steps.
  kLockstep,
  // Each agent walks at its own speed (mean 1 cell per time unit, × (1 ± speed_spread),
  // uniform, with a random phase: the simulated people of simagent): one agent samples, the map
  // takes its reading, that agent plans and steps, then the next event in time order.
  kAsync,
};
const char* TimeModelName(TimeModel t);

// When lockstep time krigs.
enum class LockstepKriging {
  // Once per time step, with all the step's readings: one variogram fit, at most one rebuild
  // (Algorithm 1: "Kriging(meas)" after every agent has sampled).
  kPerStep,
  // After every reading, one variogram fit each, though only the step's last map is read (the
  // study's first reading, kept so that its results can be reproduced).
  kPerReading,
};
const char* LockstepKrigingName(LockstepKriging k);

struct SimulationOptions {
  // Steps over all agents (the paper: 800, 8 % of a 100 × 100 map): N agents take B/N each.
  int total_steps = 800;
  // Options of strategies by name ({"coverage": {...}}), passed to the planner as
  // PlannerOptions::strategy_options; a strategy without an entry takes its defaults.
  nlohmann::json strategy_options = nlohmann::json::object();
  // Kriging: refit after each reading, rebuild the maps when the fit moves by more than this.
  double rebuild_tolerance = 0.05;
  bool refit_every_reading = true;
  int min_readings = 3;
  // Milestones, in percent of the budget, at which reconstructions are handed to the sink.
  std::vector<int> milestones_percent = {25, 50, 100};
  // How agents are kept apart (partition, separation, PtP's goal rule): the live planner's
  // rules, so the study measures what the field system does.
  search::TeamRules team;
  // The CA threshold: the truth's percentile for both maps, or each map's own.
  metrics::CaThreshold ca_threshold = metrics::CaThreshold::kTruth;
  // The spiral stops at the inscribed circle (false) or reaches the corners (true).
  bool spiral_whole_square = false;
  search::StartRule start;  // where the team starts (the spiral always starts at the centre)
  // SBS's (and PtP's) current-goal weight for the team size, where a run gives no weights.
  search::GoalWeightRule goal_weight;
  search::PtpRoute ptp_route = search::PtpRoute::kAStar;
  TimeModel time = TimeModel::kLockstep;
  LockstepKriging lockstep_kriging = LockstepKriging::kPerStep;
  // When a run's maps are kriged in a moving neighbourhood: the live service's switch (from
  // 2,000 readings, or once the global engine would hold 256 MB; 64 nearest). The paper's runs
  // (800 readings on 100 × 100 cells) stay below it, on the global engine.
  geostat::LocalKrigingSwitch local_kriging;
  double speed_spread = 0.3;  // with TimeModel::kAsync, as simagent's default

  bool IsValid(std::string* error) const;
};

// What the agents did in one time step that spends budget without news, or that the rules for
// keeping agents apart had to prevent.
struct TeamEvents {
  // Samples of a cell another agent had already measured, or measured in the same step: the
  // simulated sensor is exact, so they add nothing.
  int duplicate_samples = 0;
  int revisits = 0;      // samples of a cell the same agent had measured before (only it)
  int shared_goals = 0;  // agents holding a goal another agent also holds, after planning
  int detours = 0;       // moves off the route because its next cell was taken
  int blocked = 0;       // moves onto a taken cell because no neighbour was free
};

struct StepMetrics {
  int step = 0;        // time step, 1-based
  int cumulative = 0;  // steps taken over all agents: step × agents
  metrics::MapScore score;
  TeamEvents events;
};

struct RunResult {
  std::vector<StepMetrics> steps;
  int distinct_cells = 0;  // cells measured at least once
  int kriging_rebuilds = 0;
  int variogram_fits = 0;  // one per time step in lockstep time, one per reading in async
  double seconds = 0.0;
};

// Receives the reconstruction at each milestone (percent of the budget, cumulative steps).
using MilestoneSink =
    std::function<void(int percent, int cumulative, const std::vector<double>& estimate)>;

// The step at which a milestone is reached: the first whose cumulative count is ≥ it.
int MilestoneStep(int percent, int total_steps, int agents);

StatusOr<RunResult> SimulateRun(const RunSpec& spec, const fields::Field& truth,
                                const fields::ObstacleMask& obstacles,
                                const SimulationOptions& options, uint64_t seed,
                                const MilestoneSink& sink);

}  // namespace bionic::study
