#include "study/study_config.h"

#include <algorithm>
#include <fstream>

#include "study/paper_strategies.h"

namespace bionic::study {
namespace {

// The switch as study.json says it (the bionic kriging flags' units: MB for the memory).
nlohmann::json LocalKrigingToJson(const geostat::LocalKrigingSwitch& s) {
  return {{"from_readings", s.from_readings},
          {"max_global_mb", s.max_global_bytes >> 20},
          {"nmax", s.neighbourhood.nmax}};
}

bool SameSwitch(const geostat::LocalKrigingSwitch& a, const geostat::LocalKrigingSwitch& b) {
  return LocalKrigingToJson(a) == LocalKrigingToJson(b);
}

nlohmann::json WeightsToJson(const search::SbsWeights& w) {
  return {{"expected_value", w.expected_value},
          {"uncertainty", w.uncertainty},
          {"prefer_center", w.prefer_center},
          {"prefer_closeness", w.prefer_closeness},
          {"prefer_current_goal", w.prefer_current_goal},
          {"step_cost", w.step_cost}};
}

search::SbsWeights WeightsFromJson(const nlohmann::json& j, search::SbsWeights w) {
  w.expected_value = j.value("expected_value", w.expected_value);
  w.uncertainty = j.value("uncertainty", w.uncertainty);
  w.prefer_center = j.value("prefer_center", w.prefer_center);
  w.prefer_closeness = j.value("prefer_closeness", w.prefer_closeness);
  w.prefer_current_goal = j.value("prefer_current_goal", w.prefer_current_goal);
  w.step_cost = j.value("step_cost", w.step_cost);
  return w;
}

// Sets *out to parse(j[key]) when study.json has the key; a failure to parse is returned.
template <typename T, typename Parse>
Status ParseIfPresent(const nlohmann::json& j, const char* key, Parse parse, T* out) {
  if (!j.contains(key)) return Status::Ok();
  StatusOr<T> parsed = parse(j.at(key).get<std::string>());
  if (!parsed.ok()) return parsed.status();
  *out = *parsed;
  return Status::Ok();
}

// The readings of the paper that are switches: JSON keys and their parsers.
Status ApplySwitches(const nlohmann::json& j, StudyConfig* config) {
  SimulationOptions& sim = config->simulation;
  if (j.contains("strategy_options")) {
    const nlohmann::json& o = j.at("strategy_options");
    if (!o.is_object()) {
      return Status::InvalidArgument("strategy_options must map strategy names to objects");
    }
    for (const auto& [name, options] : o.items()) {
      BIONIC_RETURN_IF_ERROR(search::LookUpStrategy(name).status());
      if (!options.is_object()) {
        return Status::InvalidArgument("strategy_options." + name + " must be an object");
      }
    }
    sim.strategy_options = o;
  }
  config->field_generator = j.value("field_generator", config->field_generator);
  config->window_factor = j.value("window_factor", config->window_factor);
  BIONIC_RETURN_IF_ERROR(
      ParseIfPresent(j, "ca_threshold", metrics::ParseCaThreshold, &sim.ca_threshold));
  BIONIC_RETURN_IF_ERROR(
      ParseIfPresent(j, "spiral", ParseSpiralCoverage, &sim.spiral_whole_square));
  BIONIC_RETURN_IF_ERROR(ParseIfPresent(j, "start", search::StartRule::Parse, &sim.start));
  BIONIC_RETURN_IF_ERROR(
      ParseIfPresent(j, "goal_weight", search::GoalWeightRule::Parse, &sim.goal_weight));
  BIONIC_RETURN_IF_ERROR(ParseIfPresent(j, "ptp_route", search::ParsePtpRoute, &sim.ptp_route));
  BIONIC_RETURN_IF_ERROR(ParseIfPresent(j, "time", ParseTimeModel, &sim.time));
  sim.speed_spread = j.value("speed_spread", sim.speed_spread);
  BIONIC_RETURN_IF_ERROR(
      ParseIfPresent(j, "lockstep_kriging", ParseLockstepKriging, &sim.lockstep_kriging));
  if (j.contains("local_kriging")) {
    const nlohmann::json& l = j.at("local_kriging");
    geostat::LocalKrigingSwitch& s = sim.local_kriging;
    s.from_readings = l.value("from_readings", s.from_readings);
    s.max_global_bytes = l.value("max_global_mb", s.max_global_bytes >> 20) << 20;
    s.neighbourhood.nmax = l.value("nmax", s.neighbourhood.nmax);
    std::string error;
    if (!s.IsValid(&error)) return Status::InvalidArgument(error);
  }
  return Status::Ok();
}

}  // namespace

StatusOr<bool> ParseSpiralCoverage(const std::string& name) {
  if (name == "inscribed") return false;
  if (name == "square") return true;
  return Status::InvalidArgument("spiral must be inscribed or square, not '" + name + "'");
}

StatusOr<TimeModel> ParseTimeModel(const std::string& name) {
  if (name == "lockstep") return TimeModel::kLockstep;
  if (name == "async") return TimeModel::kAsync;
  return Status::InvalidArgument("time must be lockstep or async, not '" + name + "'");
}

StatusOr<LockstepKriging> ParseLockstepKriging(const std::string& name) {
  if (name == "step") return LockstepKriging::kPerStep;
  if (name == "reading") return LockstepKriging::kPerReading;
  return Status::InvalidArgument("lockstep kriging must be step or reading, not '" + name + "'");
}

fields::FbmOptions StudyConfig::FieldOptions() const {
  fields::FbmOptions options;
  options.width = width;
  options.height = height;
  options.hurst = hurst;
  options.correction = field_generator == "product" ? fields::FbmCorrection::kProduct
                                                    : fields::FbmCorrection::kLinear;
  options.window_factor = field_generator == "window" ? window_factor : 1;
  return options;
}

StudyConfig StudyConfig::Paper() {
  StudyConfig config = PaperTeamBase();
  // The team's readings chosen from the team ablation and four seeds of 20 maps, each with the
  // paper's sentence behind it in docs/study.md ("The readings of --paper"): the team starts
  // spread over the field, the current-goal weight is the sweep's for that start, and PtP walks
  // the straight shortest path.
  config.simulation.start = *search::StartRule::Parse("spread");
  config.simulation.goal_weight = search::GoalWeightRule{};
  config.simulation.ptp_route = search::PtpRoute::kLine;
  return config;
}

StudyConfig StudyConfig::PaperTeamBase() {
  StudyConfig config = PaperFirstReadings();
  // The readings chosen from the ablation, each with the paper's sentence behind it in
  // docs/study.md ("The readings of --paper").
  config.field_generator = "window";
  config.simulation.ca_threshold = metrics::CaThreshold::kOwn;
  config.simulation.spiral_whole_square = true;
  return config;
}

StudyConfig StudyConfig::PaperFirstReadings() {
  StudyConfig config;
  config.maps = 100;
  config.simulation.goal_weight.kind = search::GoalWeightRule::Kind::kPaper;
  RunSpec spiral;
  spiral.strategy = paper::kSpiral;
  spiral.agents = 1;
  config.runs.push_back(spiral);
  for (const char* s : {paper::kPtp, paper::kSbs}) {
    for (int n : {1, 2, 4, 8, 16}) {
      RunSpec r;
      r.strategy = s;
      r.agents = n;
      config.runs.push_back(r);
    }
  }
  for (const char* obstacles : {"edge_block", "blocks", "corridor"}) {
    RunSpec r;
    r.strategy = paper::kSbs;
    r.agents = 4;
    r.obstacles = obstacles;
    config.runs.push_back(r);
  }
  return config;
}

std::vector<RunSpec> StudyConfig::CrossProduct(const std::vector<std::string>& strategies,
                                               const std::vector<int>& agents,
                                               const std::vector<std::string>& obstacles) {
  std::vector<RunSpec> runs;
  for (const std::string& s : strategies) {
    const search::StrategyInfo* info = search::FindStrategy(s);
    for (int n : agents) {
      if (info != nullptr && info->single_agent && n != 1) continue;
      for (const std::string& o : obstacles) {
        RunSpec r;
        r.strategy = s;
        r.agents = n;
        r.obstacles = o;
        runs.push_back(r);
      }
    }
  }
  return runs;
}

std::vector<RunSpec> StudyConfig::Factorial(const std::vector<double>& levels, double step_cost) {
  std::vector<RunSpec> runs;
  for (double ev : levels)
    for (double unc : levels)
      for (double centre : levels)
        for (double close : levels)
          for (double goal : levels) {
            RunSpec r;
            r.strategy = paper::kSbs;
            r.agents = 1;
            r.weights = search::SbsWeights{.expected_value = ev,
                                           .uncertainty = unc,
                                           .prefer_center = centre,
                                           .prefer_closeness = close,
                                           .prefer_current_goal = goal,
                                           .step_cost = step_cost};
            runs.push_back(r);
          }
  return runs;
}

nlohmann::json StudyConfig::Fingerprint() const {
  nlohmann::json runs_json = nlohmann::json::array();
  for (const RunSpec& r : runs) {
    nlohmann::json j = {{"strategy", r.strategy}, {"agents", r.agents}, {"obstacles", r.obstacles}};
    if (r.weights) j["weights"] = WeightsToJson(*r.weights);
    runs_json.push_back(j);
  }
  nlohmann::json j = {{"maps", maps},
                      {"seed", seed},
                      {"width", width},
                      {"height", height},
                      {"hurst", hurst},
                      {"map_transform", map_transform},
                      {"steps", simulation.total_steps},
                      {"rebuild_tolerance", simulation.rebuild_tolerance},
                      {"refit_every_reading", simulation.refit_every_reading},
                      {"min_readings", simulation.min_readings},
                      {"milestones_percent", simulation.milestones_percent},
                      {"team", simulation.team.ToJson()},
                      {"runs", runs_json}};
  // The switches appear only when they differ from the first reading, so that a study recorded
  // before they existed is still the same study.
  const SimulationOptions first;
  if (field_generator != "linear") j["field_generator"] = field_generator;
  if (field_generator == "window") j["window_factor"] = window_factor;
  if (simulation.ca_threshold != first.ca_threshold) {
    j["ca_threshold"] = metrics::CaThresholdName(simulation.ca_threshold);
  }
  if (simulation.spiral_whole_square) j["spiral"] = "square";
  if (!simulation.strategy_options.empty()) j["strategy_options"] = simulation.strategy_options;
  if (simulation.start != first.start) j["start"] = simulation.start.Name();
  // The paper's rule was the only one before the rule became a switch; it enters only where it
  // sets a weight (an SBS or PtP run without weights of its own).
  const bool rule_used = std::any_of(runs.begin(), runs.end(), [](const RunSpec& r) {
    const search::StrategyInfo* info = search::FindStrategy(r.strategy);
    return !r.weights && info != nullptr && info->uses_weights;
  });
  if (rule_used && simulation.goal_weight.kind != search::GoalWeightRule::Kind::kPaper) {
    j["goal_weight"] = simulation.goal_weight.Name();
    // "tuned" names whatever table this build holds: its values are part of the study.
    if (simulation.goal_weight.kind == search::GoalWeightRule::Kind::kTuned) {
      search::GoalWeightRule table;
      table.kind = search::GoalWeightRule::Kind::kTable;
      table.table = search::TunedGoalWeights();
      j["goal_weight_table"] = table.Name();
    }
  }
  if (simulation.ptp_route != first.ptp_route) {
    j["ptp_route"] = search::PtpRouteName(simulation.ptp_route);
  }
  if (simulation.time != first.time) {
    j["time"] = TimeModelName(simulation.time);
    j["speed_spread"] = simulation.speed_spread;
  }
  // Per step is not the first reading (studies recorded before it krigged every reading), so it
  // enters, and only where it can change a run: lockstep time with more than one agent (one
  // agent's step is one reading either way).
  const bool many_agents =
      std::any_of(runs.begin(), runs.end(), [](const RunSpec& r) { return r.agents > 1; });
  if (simulation.lockstep_kriging != LockstepKriging::kPerReading &&
      simulation.time == TimeModel::kLockstep && many_agents) {
    j["lockstep_kriging"] = LockstepKrigingName(simulation.lockstep_kriging);
  }
  if (!SameSwitch(simulation.local_kriging, first.local_kriging)) {
    j["local_kriging"] = LocalKrigingToJson(simulation.local_kriging);
  }
  return j;
}

nlohmann::json StudyConfig::ToJson() const {
  nlohmann::json j = Fingerprint();
  // Always, unlike in the fingerprint (which leaves out the first reading).
  j["lockstep_kriging"] = LockstepKrigingName(simulation.lockstep_kriging);
  j["local_kriging"] = LocalKrigingToJson(simulation.local_kriging);
  j["goal_weight"] = simulation.goal_weight.Name();
  j["jobs"] = jobs;
  j["out"] = out_dir;
  if (!dump_dir.empty()) j["dump"] = dump_dir;
  return j;
}

StatusOr<StudyConfig> StudyConfig::FromJson(const nlohmann::json& j) {
  StudyConfig config;
  try {
    config.maps = j.value("maps", config.maps);
    config.seed = j.value("seed", config.seed);
    config.width = j.value("width", config.width);
    config.height = j.value("height", config.height);
    config.hurst = j.value("hurst", config.hurst);
    config.map_transform = j.value("map_transform", config.map_transform);
    config.simulation.total_steps = j.value("steps", config.simulation.total_steps);
    config.simulation.rebuild_tolerance =
        j.value("rebuild_tolerance", config.simulation.rebuild_tolerance);
    config.simulation.refit_every_reading =
        j.value("refit_every_reading", config.simulation.refit_every_reading);
    config.simulation.min_readings = j.value("min_readings", config.simulation.min_readings);
    if (j.contains("milestones_percent")) {
      config.simulation.milestones_percent = j.at("milestones_percent").get<std::vector<int>>();
    }
    if (j.contains("team")) {
      StatusOr<search::TeamRules> team = search::TeamRules::FromJson(j.at("team"));
      if (!team.ok()) return team.status().WithContext("study configuration");
      config.simulation.team = *team;
    }
    BIONIC_RETURN_IF_ERROR(ApplySwitches(j, &config));
    config.jobs = j.value("jobs", config.jobs);
    config.out_dir = j.value("out", config.out_dir);
    config.dump_dir = j.value("dump", config.dump_dir);
    if (!j.contains("runs") || !j.at("runs").is_array()) {
      return Status::InvalidArgument("study configuration needs a \"runs\" array");
    }
    for (const nlohmann::json& r : j.at("runs")) {
      RunSpec spec;
      spec.strategy = r.value("strategy", std::string(search::kDefaultStrategy));
      BIONIC_RETURN_IF_ERROR(search::LookUpStrategy(spec.strategy).status());
      spec.agents = r.value("agents", 1);
      spec.obstacles = r.value("obstacles", std::string("none"));
      if (r.contains("weights")) {
        spec.weights =
            WeightsFromJson(r.at("weights"), config.simulation.goal_weight.Weights(spec.agents));
      }
      config.runs.push_back(spec);
    }
  } catch (const nlohmann::json::exception& e) {
    return Status::InvalidArgument(std::string("study configuration: ") + e.what());
  }
  std::string error;
  if (!config.IsValid(&error)) return Status::InvalidArgument(error);
  return config;
}

StatusOr<StudyConfig> StudyConfig::FromJsonFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) return Status::NotFound("cannot open study configuration " + path);
  nlohmann::json j = nlohmann::json::parse(in, nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded()) return Status::InvalidArgument(path + " is not valid JSON");
  StatusOr<StudyConfig> config = FromJson(j);
  if (!config.ok()) return config.status().WithContext(path);
  return config;
}

bool StudyConfig::IsValid(std::string* error) const {
  if (maps < 1) {
    *error = "study maps must be at least 1";
    return false;
  }
  if (width < 10 || height < 10) {
    *error = "study width and height must be at least 10 cells";
    return false;
  }
  if (!(hurst > 0.0 && hurst < 1.0)) {
    *error = "study hurst must be in (0, 1)";
    return false;
  }
  if (field_generator != "linear" && field_generator != "product" && field_generator != "window") {
    *error = "study field_generator must be linear, product or window";
    return false;
  }
  if (window_factor < 1 || window_factor > 16) {
    *error = "study window_factor must be in [1, 16]";
    return false;
  }
  if (map_transform != "none" && map_transform != "scurve") {
    *error = "study map_transform must be none or scurve";
    return false;
  }
  if (runs.empty()) {
    *error = "study has no configurations to run";
    return false;
  }
  for (const RunSpec& r : runs) {
    if (r.agents < 1 || r.agents > simulation.total_steps) {
      *error = "study agents must be between 1 and the step budget";
      return false;
    }
    const search::StrategyInfo* info = search::FindStrategy(r.strategy);
    if (info == nullptr || info->external) {
      *error = "study strategy '" + r.strategy + "' is not one the study can run (" +
               search::StrategyNameList() + ", not external ones)";
      return false;
    }
    if (info->single_agent && r.agents != 1) {
      *error = "strategy " + r.strategy + " runs with one agent only";
      return false;
    }
    if (r.weights && !r.weights->IsValid(error)) return false;
  }
  if (jobs < 0) {
    *error = "study jobs must be ≥ 0";
    return false;
  }
  return simulation.IsValid(error);
}

}  // namespace bionic::study
