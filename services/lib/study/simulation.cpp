#include "study/simulation.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>

#include "core/random.h"
#include "geostat/live_kriging.h"
#include "geostat/proxy_maps.h"

namespace bionic::study {

search::SbsWeights RunSpec::EffectiveWeights(const search::GoalWeightRule& goal_weight) const {
  return weights ? *weights : goal_weight.Weights(agents);
}

std::string RunSpec::Key() const {
  char buffer[128];
  std::snprintf(buffer, sizeof buffer, "%s-n%02d-%s", strategy.c_str(), agents, obstacles.c_str());
  std::string key = buffer;
  for (char& c : key) {
    if (c == '/' || c == ':' || c == ' ') c = '_';
  }
  if (weights) {
    std::snprintf(buffer, sizeof buffer, "-w%g_%g_%g_%g_%g_%g", weights->expected_value,
                  weights->uncertainty, weights->prefer_center, weights->prefer_closeness,
                  weights->prefer_current_goal, weights->step_cost);
    key += buffer;
  }
  return key;
}

const char* TimeModelName(TimeModel t) { return t == TimeModel::kAsync ? "async" : "lockstep"; }

const char* LockstepKrigingName(LockstepKriging k) {
  return k == LockstepKriging::kPerReading ? "reading" : "step";
}

bool SimulationOptions::IsValid(std::string* error) const {
  if (start.kind == search::StartKind::kFile && start.file.empty()) {
    *error = "SimulationOptions.start.file is needed with the file start rule";
    return false;
  }
  if (!(speed_spread >= 0.0 && speed_spread < 1.0)) {
    *error = "SimulationOptions.speed_spread must be in [0, 1)";
    return false;
  }
  if (total_steps < 1) {
    *error = "SimulationOptions.total_steps must be at least 1";
    return false;
  }
  if (!(rebuild_tolerance >= 0.0)) {
    *error = "SimulationOptions.rebuild_tolerance must be ≥ 0";
    return false;
  }
  for (int p : milestones_percent) {
    if (p < 1 || p > 100) {
      *error = "SimulationOptions.milestones_percent must be in [1, 100]";
      return false;
    }
  }
  return team.IsValid(error) && local_kriging.IsValid(error);
}

int MilestoneStep(int percent, int total_steps, int agents) {
  const int per_agent = total_steps / agents;
  const int wanted = (total_steps * percent + 99) / 100;  // cumulative steps, rounded up
  const int step = (wanted + agents - 1) / agents;
  return std::clamp(step, 1, per_agent);
}

namespace {

// One run's state as it goes: the team, what was sampled, the kriging and the rows so far.
// Sample, Krige and the views are Algorithm 1's steps; RunAsync and RunLockstep drive them.
class Run {
 public:
  Run(const RunSpec& spec, const fields::Field& truth, const fields::ObstacleMask& obstacles,
      const SimulationOptions& options, const search::StrategyInfo& strategy,
      std::unique_ptr<search::Planner> planner, std::unique_ptr<geostat::LiveKriging> kriging,
      const std::vector<search::Cell>& starts, uint64_t seed, const MilestoneSink& sink)
      : spec_(spec),
        truth_(truth),
        obstacles_(obstacles),
        options_(options),
        strategy_(strategy),
        planner_(std::move(planner)),
        kriging_(std::move(kriging)),
        seed_(seed),
        sink_(sink),
        w_(truth.width),
        h_(truth.height),
        per_agent_(options.total_steps / spec.agents),
        scorer_(truth.values, options.ca_threshold),
        memory_(static_cast<size_t>(spec.agents)),
        first_sampler_(static_cast<size_t>(w_) * h_, -1),
        shared_cell_(static_cast<size_t>(w_) * h_, 0),
        sampled_at_(static_cast<size_t>(w_) * h_, 0),
        team_(search::TeamAt(starts)) {
    for (int a = 0; a < spec.agents; ++a)
      memory_[a].seed = Random::Derive(seed, static_cast<uint64_t>(a));
    for (int p : options.milestones_percent) {
      milestone_steps_.push_back(MilestoneStep(p, options.total_steps, spec.agents));
    }
  }

  // Agent a's k-th reading falls at (phase_a + k) / speed_a. Events run in time order (ties by
  // id); after every `agents` readings a row is scored, so rows and milestones are those of
  // lockstep time, counted in readings.
  Status RunAsync() {
    std::vector<double> next_time(static_cast<size_t>(spec_.agents)), period(next_time.size());
    for (int a = 0; a < spec_.agents; ++a) {
      Random random(Random::Derive(seed_, 1000 + static_cast<uint64_t>(a)));
      const double speed = 1.0 + options_.speed_spread * (2.0 * random.Uniform() - 1.0);
      period[a] = 1.0 / speed;
      next_time[a] = random.Uniform() * period[a];
    }
    const int total = per_agent_ * spec_.agents;
    TeamEvents events;
    for (int reading = 1; reading <= total; ++reading) {
      const int a = static_cast<int>(std::min_element(next_time.begin(), next_time.end()) -
                                     next_time.begin());
      next_time[a] += period[a];
      const int step = (reading + spec_.agents - 1) / spec_.agents;
      Sample(a, step, /*same_step_is_duplicate=*/false, &events);
      BIONIC_RETURN_IF_ERROR(Krige());
      if (reading % spec_.agents == 0) {
        CountSharedGoals(&events);
        Score(step, reading, events);
        events = TeamEvents{};
      }
      if (reading == total) break;
      const search::MapView map = MapView();
      auto plan = planner_->Plan(static_cast<size_t>(a), team_, map, &memory_[a]);
      if (!plan.ok()) return plan.status().WithContext("planning");
      team_[a].Follow(*plan);
      events.detours += plan->detoured ? 1 : 0;
      events.blocked += plan->blocked ? 1 : 0;
    }
    return Status::Ok();
  }

  // Lockstep time (Algorithm 1): every agent samples, the map is kriged, every agent plans.
  Status RunLockstep() {
    for (int step = 1; step <= per_agent_; ++step) {
      TeamEvents events;
      for (int a = 0; a < spec_.agents; ++a) {
        Sample(a, step, /*same_step_is_duplicate=*/true, &events);
        if (options_.lockstep_kriging == LockstepKriging::kPerReading) {
          BIONIC_RETURN_IF_ERROR(Krige());
        }
      }
      BIONIC_RETURN_IF_ERROR(Krige());
      Score(step, step * spec_.agents, events);
      if (step == per_agent_) break;

      search::MapView map = MapView();
      // Every agent of a strategy that scores by the SBS weights scores this map: it is
      // normalised once for all of them.
      if (strategy_.uses_weights && spec_.agents > 1) {
        normalised_map_.Assign(obstacles_, map);
        map.normalised = &normalised_map_;
      }
      // Agents plan one after the other and each sees the others' newest positions, goals and
      // routes (the step an agent has just taken is no longer ahead of it).
      for (int a = 0; a < spec_.agents; ++a) {
        auto plan = planner_->Plan(static_cast<size_t>(a), team_, map, &memory_[a]);
        if (!plan.ok()) return plan.status().WithContext("planning");
        team_[a].Follow(*plan);
        result_.steps.back().events.detours += plan->detoured ? 1 : 0;
        result_.steps.back().events.blocked += plan->blocked ? 1 : 0;
      }
      CountSharedGoals(&result_.steps.back().events);
    }
    return Status::Ok();
  }

  RunResult Finish(std::chrono::steady_clock::time_point start_time) {
    result_.distinct_cells = static_cast<int>(sampled_cells_.size());
    result_.kriging_rebuilds = static_cast<int>(kriging_->rebuilds());
    result_.variogram_fits = static_cast<int>(kriging_->fits());
    result_.seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start_time).count();
    return std::move(result_);
  }

 private:
  // Agent a samples where it stands. The simulated sensor is exact, so a cell sampled before
  // adds nothing and is not kriged twice. In lockstep time a cell two agents sample in one step
  // is a duplicate for both.
  void Sample(int a, int step, bool same_step_is_duplicate, TeamEvents* events) {
    const search::Cell c = team_[a].seed.cell;
    const size_t g = static_cast<size_t>(c.row) * w_ + c.col;
    if (first_sampler_[g] >= 0) {
      const bool by_another = first_sampler_[g] != a || shared_cell_[g] ||
                              (same_step_is_duplicate && sampled_at_[g] == step);
      if (by_another) {
        ++events->duplicate_samples;
        shared_cell_[g] = 1;
      } else {
        ++events->revisits;
      }
      sampled_at_[g] = step;
      return;
    }
    first_sampler_[g] = a;
    sampled_at_[g] = step;
    sampled_cells_.push_back(c);
    value_sum_ += truth_.values[g];
    step_readings_.push_back({c.col + 0.5, c.row + 0.5, truth_.values[g]});
  }

  // The kriging of the readings sampled since the last one: once per time step in lockstep
  // time (one fit of the variogram to all readings, as Algorithm 1's Kriging(meas)) unless
  // told to krige every reading, once per reading in async time.
  Status Krige() {
    auto update = kriging_->AddAll(step_readings_);
    step_readings_.clear();
    if (!update.ok()) return update.status().WithContext("kriging");
    return Status::Ok();
  }

  // Before the first map, the reconstruction is the mean of the readings.
  const std::vector<double>* Reconstruction() {
    if (kriging_->ready()) return &kriging_->estimate();
    constant_map_.assign(static_cast<size_t>(w_) * h_, value_sum_ / sampled_cells_.size());
    return &constant_map_;
  }

  // A row of the run's metrics, handed to the sink at a milestone.
  void Score(int step, int cumulative, const TeamEvents& events) {
    const std::vector<double>* estimate = Reconstruction();
    StepMetrics m;
    m.step = step;
    m.cumulative = cumulative;
    m.score = scorer_.Score(*estimate);
    m.events = events;
    result_.steps.push_back(m);
    if (!sink_) return;
    for (size_t k = 0; k < milestone_steps_.size(); ++k) {
      if (milestone_steps_[k] == step) sink_(options_.milestones_percent[k], cumulative, *estimate);
    }
  }

  search::MapView MapView() {
    search::MapView map;
    if (kriging_->ready()) {
      map.estimate = &kriging_->estimate();
      map.uncertainty = &kriging_->variance();
    } else {
      geostat::ProxyMaps(obstacles_.width, obstacles_.height, sampled_cells_, &proxy_estimate_,
                         &proxy_uncertainty_);
      map.estimate = &proxy_estimate_;
      map.uncertainty = &proxy_uncertainty_;
    }
    return map;
  }

  // Every agent of a goal that more than one holds.
  void CountSharedGoals(TeamEvents* events) const {
    std::map<std::pair<int, int>, int> holders;
    for (const search::TeamMember& t : team_) {
      if (t.goal) ++holders[{t.goal->col, t.goal->row}];
    }
    for (const auto& [goal, count] : holders) {
      if (count > 1) events->shared_goals += count;
    }
  }

  const RunSpec& spec_;
  const fields::Field& truth_;
  const fields::ObstacleMask& obstacles_;
  const SimulationOptions& options_;
  const search::StrategyInfo& strategy_;
  std::unique_ptr<search::Planner> planner_;
  std::unique_ptr<geostat::LiveKriging> kriging_;
  uint64_t seed_;
  const MilestoneSink& sink_;
  const int w_, h_, per_agent_;
  const metrics::MapScorer scorer_;
  std::vector<search::AgentMemory> memory_;
  std::vector<int> milestone_steps_;
  // Who measured each cell first (−1: nobody), whether another agent measured it too, and the
  // step it was last measured in.
  std::vector<int> first_sampler_;
  std::vector<uint8_t> shared_cell_;
  std::vector<int> sampled_at_;
  std::vector<search::Cell> sampled_cells_;
  double value_sum_ = 0.0;
  std::vector<double> proxy_estimate_, proxy_uncertainty_, constant_map_;
  // What each agent's plan knows of the others: where they stand, their goals, their routes.
  search::Team team_;
  search::NormalisedMap normalised_map_;
  std::vector<geostat::Reading> step_readings_;
  RunResult result_;
};

}  // namespace

StatusOr<RunResult> SimulateRun(const RunSpec& spec, const fields::Field& truth,
                                const fields::ObstacleMask& obstacles,
                                const SimulationOptions& options, uint64_t seed,
                                const MilestoneSink& sink) {
  std::string error;
  if (!options.IsValid(&error)) return Status::InvalidArgument(error);
  if (spec.agents < 1 || spec.agents > options.total_steps) {
    return Status::InvalidArgument("a run needs between 1 and total_steps agents");
  }
  StatusOr<const search::StrategyInfo*> info = search::LookUpStrategy(spec.strategy);
  if (!info.ok()) return info.status();
  const search::StrategyInfo& strategy = **info;
  if (strategy.external) {
    return Status::InvalidArgument("strategy " + spec.strategy +
                                   " is planned outside the project and cannot run in the study");
  }
  if (strategy.single_agent && spec.agents != 1) {
    return Status::InvalidArgument("strategy " + spec.strategy + " runs with one agent only");
  }
  if (truth.width != obstacles.width || truth.height != obstacles.height) {
    return Status::InvalidArgument("the field and the obstacle mask differ in size");
  }
  const auto start_time = std::chrono::steady_clock::now();
  const int w = truth.width, h = truth.height;
  const int per_agent = options.total_steps / spec.agents;

  search::PlannerOptions planner_options;
  planner_options.obstacles = obstacles;
  planner_options.strategy = spec.strategy;
  planner_options.weights = spec.EffectiveWeights(options.goal_weight);
  planner_options.ptp_route = options.ptp_route;
  planner_options.spiral_steps = per_agent;
  planner_options.steps_per_agent = per_agent;
  planner_options.strategy_options =
      options.strategy_options.value(spec.strategy, nlohmann::json::object());
  planner_options.spiral_whole_square = options.spiral_whole_square;
  planner_options.team = options.team;
  auto planner = search::Planner::Create(planner_options);
  if (!planner.ok()) return planner.status();

  // The simulation's grid: cells of 1 m with the origin at the south-west corner.
  geostat::LiveKrigingOptions kriging_options;
  kriging_options.grid.width = w;
  kriging_options.grid.height = h;
  kriging_options.grid.cell_size_m = 1.0;
  kriging_options.kriging.threads = 1;  // runs are parallel, each on one thread
  // A run's readings are at most its budget, at as many distinct cells: the factor is sized for
  // them once (up to 2048 locations, 32 MB; a larger budget grows it from there).
  kriging_options.kriging.reserve_locations =
      std::min<size_t>({static_cast<size_t>(per_agent) * static_cast<size_t>(spec.agents),
                        static_cast<size_t>(w) * static_cast<size_t>(h), 2048});
  kriging_options.min_readings = options.min_readings;
  kriging_options.refit_every_reading = options.refit_every_reading;
  kriging_options.rebuild_tolerance = options.rebuild_tolerance;
  kriging_options.local = options.local_kriging;
  auto kriging = geostat::LiveKriging::Create(kriging_options);
  if (!kriging.ok()) return kriging.status();

  // The spiral starts at the centre whatever the rule: it is a spiral out from the centre.
  const search::StartRule start_rule =
      strategy.starts_at_centre ? search::StartRule{} : options.start;
  StatusOr<std::vector<search::Cell>> start_cells =
      search::StartCells(start_rule, obstacles, spec.agents, seed);
  if (!start_cells.ok()) return start_cells.status();
  const std::vector<search::Cell> starts = std::move(start_cells).value();
  if (static_cast<int>(starts.size()) < spec.agents) {
    return Status::InvalidArgument("fewer free cells than agents");
  }
  Run run(spec, truth, obstacles, options, strategy, std::move(planner).value(),
          std::move(kriging).value(), starts, seed, sink);
  BIONIC_RETURN_IF_ERROR(options.time == TimeModel::kAsync ? run.RunAsync() : run.RunLockstep());
  return run.Finish(start_time);
}

}  // namespace bionic::study
