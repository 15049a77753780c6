// `bionic study`: the paper's simulation study (or any subset of it), resumable, with tables,
// plots and a report.
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <iostream>

#include "cli/command.h"
#include "cli/parse.h"
#include "geostat/neighbourhood_options.h"
#include "search/strategy.h"
#include "study/ablation.h"
#include "study/dry_run.h"
#include "study/goal_weight_sweep.h"
#include "study/run_plan.h"
#include "study/study_report.h"
#include "study/study_runner.h"

namespace bionic::cli {
namespace {

struct StudyArgs {
  bool paper = false;
  bool factorial = false;
  bool report_only = false;
  bool ablation = false;
  std::string ablation_set = "readings";
  bool dry_run = false;
  std::string shard;  // "I/N"; empty: the whole study
  int sample = 16;
  std::string config_file;
  int maps = 100;
  uint64_t seed = 1;
  int steps = 800;
  std::string agents = "1,2,4,8,16";
  std::string strategies = "spiral,ptp,sbs";
  std::string with;  // strategies added to a preset's runs
  std::string obstacles = "none";
  std::string weights;
  std::string levels = "0,0.1,1,10,100";
  std::string goal_weight_sweep;  // weights; empty: no sweep
  double step_cost = 0.01;
  double rebuild_tolerance = 0.05;
  std::string partition = "walking";
  std::string partition_scope = "scores";
  int separation_cells = 3;
  double separation_penalty = 10.0;
  std::string ptp_goal = "sbs";
  std::string map_transform;
  std::string field_generator = "linear";
  int window_factor = 4;
  std::string ca_threshold = "truth";
  std::string spiral = "inscribed";
  std::string start = "centre";
  std::string goal_weight = "tuned";
  std::string ptp_route = "astar";
  double hurst = 0.7;
  std::string time = "lockstep";
  std::string lockstep_kriging = "step";
  // The live kriging service's switch to a moving neighbourhood, in its flags' units.
  size_t local_from = geostat::LocalKrigingSwitch{}.from_readings;
  size_t global_max_mb = geostat::LocalKrigingSwitch{}.max_global_bytes >> 20;
  size_t nmax = geostat::NeighbourhoodOptions{}.nmax;
  double speed_spread = 0.3;
  int jobs = 0;
  std::string out = "study";
  std::string dump;
};

StatusOr<std::vector<double>> ParseNumbers(const std::string& text, const std::string& flag) {
  StatusOr<std::vector<std::string>> items = ParseNameList(text, flag);
  if (!items.ok()) return items.status();
  std::vector<double> values;
  for (const std::string& item : *items) {
    char* end = nullptr;
    const double v = std::strtod(item.c_str(), &end);
    if (*end != '\0' || !std::isfinite(v) || v < 0) {
      return Status::InvalidArgument(flag + " '" + text + "' must be non-negative numbers");
    }
    values.push_back(v);
  }
  return values;
}

using Given = std::function<bool(const char*)>;

// The study before the flags that override it: a file, an ablation's base, --paper, a sweep,
// the factorial, or the cross product the flags name.
StatusOr<study::StudyConfig> BaseConfig(const StudyArgs& a) {
  study::StudyConfig config;
  if (!a.config_file.empty()) {
    StatusOr<study::StudyConfig> loaded = study::StudyConfig::FromJsonFile(a.config_file);
    if (!loaded.ok()) return loaded.status();
    config = *loaded;
  } else if (a.ablation) {
    StatusOr<study::AblationSet> set = study::ParseAblationSet(a.ablation_set);
    if (!set.ok()) return set.status().WithContext("--ablation-set");
    config = study::AblationBase(*set);
  } else if (a.paper) {
    config = study::StudyConfig::Paper();
  } else if (!a.goal_weight_sweep.empty()) {
    StatusOr<std::vector<double>> weights =
        ParseNumbers(a.goal_weight_sweep, "--goal-weight-sweep");
    if (!weights.ok()) return weights.status();
    StatusOr<std::vector<int>> agents = ParseIntList(a.agents, "--agents");
    if (!agents.ok()) return agents.status();
    config.runs = study::GoalWeightSweepRuns(*weights, *agents);
  } else if (a.factorial) {
    StatusOr<std::vector<double>> levels = ParseNumbers(a.levels, "--levels");
    if (!levels.ok()) return levels.status();
    config.runs = study::StudyConfig::Factorial(*levels, a.step_cost);
    config.map_transform = "scurve";
  } else {
    StatusOr<std::vector<std::string>> names = ParseNameList(a.strategies, "--strategies");
    if (!names.ok()) return names.status();
    std::vector<std::string> strategies;
    for (const std::string& n : *names) {
      BIONIC_RETURN_IF_ERROR(search::LookUpStrategy(n).status());
      strategies.push_back(n);
    }
    StatusOr<std::vector<int>> agents = ParseIntList(a.agents, "--agents");
    if (!agents.ok()) return agents.status();
    StatusOr<std::vector<std::string>> obstacles = ParseNameList(a.obstacles, "--obstacles");
    if (!obstacles.ok()) return obstacles.status();
    config.runs = study::StudyConfig::CrossProduct(strategies, *agents, *obstacles);
    if (!a.weights.empty()) {
      StatusOr<std::vector<double>> w = ParseNumbers(a.weights, "--weights");
      if (!w.ok()) return w.status();
      if (w->size() != 6) {
        return Status::InvalidArgument(
            "--weights takes six numbers: expected_value,uncertainty,prefer_center,"
            "prefer_closeness,prefer_current_goal,step_cost");
      }
      for (study::RunSpec& r : config.runs) {
        r.weights = search::SbsWeights{(*w)[0], (*w)[1], (*w)[2], (*w)[3], (*w)[4], (*w)[5]};
      }
    }
  }
  return config;
}

// --with: the named strategies at the --agents counts, beside the runs already there.
Status AddWithStrategies(const StudyArgs& a, study::StudyConfig* config) {
  StatusOr<std::vector<std::string>> names = ParseNameList(a.with, "--with");
  if (!names.ok()) return names.status();
  StatusOr<std::vector<int>> agents = ParseIntList(a.agents, "--agents");
  if (!agents.ok()) return agents.status();
  for (const std::string& n : *names) BIONIC_RETURN_IF_ERROR(search::LookUpStrategy(n).status());
  for (const study::RunSpec& r : study::StudyConfig::CrossProduct(*names, *agents, {"none"})) {
    const bool there = std::any_of(config->runs.begin(), config->runs.end(),
                                   [&](const study::RunSpec& x) { return x.Key() == r.Key(); });
    if (!there) config->runs.push_back(r);
  }
  return Status::Ok();
}

// The readings of the paper's ambiguous points, time and kriging, where given.
Status ApplyReadingFlags(const StudyArgs& a, const Given& given, study::StudyConfig* config) {
  study::StudyConfig& c = *config;
  if (given("--ca-threshold")) {
    StatusOr<metrics::CaThreshold> t = metrics::ParseCaThreshold(a.ca_threshold);
    if (!t.ok()) return t.status().WithContext("--ca-threshold");
    c.simulation.ca_threshold = *t;
  }
  if (given("--spiral")) {
    StatusOr<bool> square = study::ParseSpiralCoverage(a.spiral);
    if (!square.ok()) return square.status().WithContext("--spiral");
    c.simulation.spiral_whole_square = *square;
  }
  if (given("--start")) {
    StatusOr<search::StartRule> start = search::StartRule::Parse(a.start);
    if (!start.ok()) return start.status().WithContext("--start");
    c.simulation.start = *start;
  }
  if (given("--goal-weight")) {
    StatusOr<search::GoalWeightRule> rule = search::GoalWeightRule::Parse(a.goal_weight);
    if (!rule.ok()) return rule.status().WithContext("--goal-weight");
    c.simulation.goal_weight = *rule;
  }
  if (given("--ptp-route")) {
    StatusOr<search::PtpRoute> route = search::ParsePtpRoute(a.ptp_route);
    if (!route.ok()) return route.status().WithContext("--ptp-route");
    c.simulation.ptp_route = *route;
  }
  if (given("--hurst")) c.hurst = a.hurst;
  if (given("--time")) {
    StatusOr<study::TimeModel> t = study::ParseTimeModel(a.time);
    if (!t.ok()) return t.status().WithContext("--time");
    c.simulation.time = *t;
  }
  if (given("--speed-spread")) c.simulation.speed_spread = a.speed_spread;
  if (given("--lockstep-kriging")) {
    StatusOr<study::LockstepKriging> k = study::ParseLockstepKriging(a.lockstep_kriging);
    if (!k.ok()) return k.status().WithContext("--lockstep-kriging");
    c.simulation.lockstep_kriging = *k;
  }
  geostat::LocalKrigingSwitch& local = c.simulation.local_kriging;
  if (given("--local-from")) local.from_readings = a.local_from;
  if (given("--global-max-mb")) local.max_global_bytes = a.global_max_mb << 20;
  if (given("--nmax")) local.neighbourhood.nmax = a.nmax;
  return Status::Ok();
}

// How agents are kept apart, where given.
Status ApplyTeamFlags(const StudyArgs& a, const Given& given, search::TeamRules* rules) {
  search::TeamRules& team = *rules;
  if (given("--partition")) {
    StatusOr<search::PartitionMetric> m = search::ParsePartitionMetric(a.partition);
    if (!m.ok()) return m.status().WithContext("--partition");
    team.partition_metric = *m;
  }
  if (given("--partition-scope")) {
    StatusOr<search::PartitionScope> s = search::ParsePartitionScope(a.partition_scope);
    if (!s.ok()) return s.status().WithContext("--partition-scope");
    team.partition_scope = *s;
  }
  if (given("--separation-cells")) team.separation_cells = a.separation_cells;
  if (given("--separation-penalty")) team.separation_penalty = a.separation_penalty;
  if (given("--ptp-goal")) {
    if (a.ptp_goal != "sbs" && a.ptp_goal != "no-current-goal") {
      return Status::InvalidArgument("--ptp-goal must be sbs or no-current-goal");
    }
    team.ptp_current_goal_term = a.ptp_goal == "sbs";
  }
  return Status::Ok();
}

StatusOr<study::StudyConfig> BuildConfig(const StudyArgs& a, const CLI::App& sub) {
  StatusOr<study::StudyConfig> base = BaseConfig(a);
  if (!base.ok()) return base.status();
  study::StudyConfig config = std::move(base).value();
  // Flags given explicitly override the preset or the file.
  const Given given = [&](const char* name) { return sub.get_option(name)->count() > 0; };
  if (given("--with")) BIONIC_RETURN_IF_ERROR(AddWithStrategies(a, &config));
  // Without a file or --paper the defaults of the flags apply too.
  const bool from_flags = a.config_file.empty() && !a.paper && !a.ablation;
  if (given("--maps") || from_flags) config.maps = a.maps;
  if (given("--seed")) config.seed = a.seed;
  if (given("--steps")) config.simulation.total_steps = a.steps;
  if (given("--rebuild-tolerance")) config.simulation.rebuild_tolerance = a.rebuild_tolerance;
  if (given("--map-transform")) config.map_transform = a.map_transform;
  if (given("--field-generator")) config.field_generator = a.field_generator;
  if (given("--window-factor")) config.window_factor = a.window_factor;
  BIONIC_RETURN_IF_ERROR(ApplyReadingFlags(a, given, &config));
  BIONIC_RETURN_IF_ERROR(ApplyTeamFlags(a, given, &config.simulation.team));
  if (given("--jobs")) config.jobs = a.jobs;
  if (given("--out") || a.config_file.empty()) config.out_dir = a.out;
  if (given("--dump")) config.dump_dir = a.dump;
  std::string error;
  if (!config.IsValid(&error)) return Status::InvalidArgument(error);
  return config;
}

Status RunAblationCommand(const study::StudyConfig& config, const std::string& set_name,
                          bool report_only) {
  StatusOr<study::AblationSet> set = study::ParseAblationSet(set_name);
  if (!set.ok()) return set.status().WithContext("--ablation-set");
  std::string current;
  auto last_line = std::chrono::steady_clock::now() - std::chrono::hours(1);
  auto progress = [&](const std::string& variant, const study::StudyProgress& p) {
    const auto now = std::chrono::steady_clock::now();
    if (variant != current || p.done == p.total || now - last_line > std::chrono::seconds(30)) {
      std::fprintf(stderr, "%-18s %s\n", variant.c_str(), study::FormatProgress(p).c_str());
      current = variant;
      last_line = now;
    }
  };
  std::cerr << "bionic study --ablation: " << study::AblationVariants(*set).size() << " variants × "
            << config.runs.size() << " configurations × " << config.maps << " maps into "
            << config.out_dir << "\n";
  const auto start = std::chrono::steady_clock::now();
  BIONIC_RETURN_IF_ERROR(study::RunAblation(config, *set, report_only, progress));
  std::cerr << "bionic study --ablation: "
            << static_cast<long>(
                   std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count())
            << " s\n";
  std::cout << "claims: " << config.out_dir << "/claims.md\n";
  return Status::Ok();
}

// Exit status of --report-only when runs are missing: the tables were written from the runs
// that have finished, but they are not the whole study.
constexpr int kExitIncomplete = 3;

Status RunStudyCommand(const StudyArgs& args, const CLI::App& sub, int* exit_code) {
  StatusOr<study::StudyConfig> config = BuildConfig(args, sub);
  if (!config.ok()) return config.status();
  if (args.ablation) return RunAblationCommand(*config, args.ablation_set, args.report_only);
  study::Shard shard;
  if (!args.shard.empty()) {
    StatusOr<study::Shard> parsed = study::ParseShard(args.shard);
    if (!parsed.ok()) return parsed.status();
    shard = *parsed;
  }
  if (args.report_only && (args.dry_run || !args.shard.empty())) {
    return Status::InvalidArgument(
        "--report-only merges every shard; it takes no --shard or "
        "--dry-run");
  }
  if (args.dry_run) {
    study::DryRunOptions options;
    options.sample_runs = args.sample;
    options.shard = shard;
    std::cerr << "bionic study --dry-run: timing a sample of the runs (nothing is written)\n";
    StatusOr<study::DryRunEstimate> estimate = study::EstimateStudy(*config, options);
    if (!estimate.ok()) return estimate.status();
    std::cout << study::FormatEstimate(*estimate, shard);
    return Status::Ok();
  }
  if (args.report_only) BIONIC_RETURN_IF_ERROR(study::CheckFingerprint(*config));
  double wall = 0.0;
  if (!args.report_only) {
    const bool tty = isatty(STDERR_FILENO);
    auto last_line = std::chrono::steady_clock::now() - std::chrono::hours(1);
    size_t last_done = 0;
    auto progress = [&](const study::StudyProgress& p) {
      const auto now = std::chrono::steady_clock::now();
      if (tty) {
        std::fprintf(stderr, "\r%s", study::FormatProgress(p).c_str());
      } else if (p.done == p.total || now - last_line > std::chrono::seconds(30) ||
                 p.done >= last_done + std::max<size_t>(1, p.total / 20)) {
        std::fprintf(stderr, "%s\n", study::FormatProgress(p).c_str());
        last_line = now;
        last_done = p.done;
      }
    };
    std::cerr << "bionic study: " << (shard.IsWhole() ? "" : "shard " + shard.ToString() + " of ")
              << config->runs.size() << " configurations × " << config->maps << " maps into "
              << config->out_dir << "\n";
    StatusOr<study::StudySummary> summary = study::RunStudy(*config, shard, progress);
    if (tty) std::fprintf(stderr, "\n");
    if (!summary.ok()) return summary.status();
    wall = summary->wall_s;
    std::cerr << "bionic study: " << summary->runs << " runs in " << static_cast<long>(wall)
              << " s (" << summary->resumed << " found from an earlier invocation)\n";
    if (!args.shard.empty()) {
      // The report is the merge of every shard: written once by --report-only, not by each.
      std::cout << "shard " << shard.ToString() << " done; merge the shards with --report-only\n";
      return Status::Ok();
    }
  }
  StatusOr<study::StudyResults> results = study::LoadResults(*config);
  if (!results.ok()) return results.status();
  BIONIC_RETURN_IF_ERROR(study::WriteReport(*results, wall));
  bool weight_variants = false;
  for (const study::ConfigResults& c : results->configs) weight_variants |= c.weight_variant;
  if (!args.goal_weight_sweep.empty()) {
    StatusOr<std::vector<study::SweepChoice>> choices = study::WriteGoalWeightSweep(*results);
    if (!choices.ok()) return choices.status();
    std::cout << "best current-goal weight per team size (" << config->out_dir
              << "/goal_weight_sweep.md):\n";
    for (const study::SweepChoice& c : *choices) {
      std::cout << "  N=" << c.agents << ": " << c.best_weight << " (score " << c.best_score
                << ")\n";
    }
    std::cout << "as a rule: --goal-weight " << study::SweepRuleName(*choices) << "\n";
  } else if (weight_variants) {
    StatusOr<std::string> ranking = study::WriteFactorialRanking(*results, 10);
    if (!ranking.ok()) return ranking.status();
    std::cout << "best weight combinations (" << config->out_dir << "/factorial.csv):\n"
              << *ranking;
  }
  std::cout << "report: " << config->out_dir << "/report.md\n";
  const size_t missing = study::MissingRunCount(*results);
  if (missing > 0) {
    std::cerr << "bionic study: " << missing << " of " << config->runs.size() * config->maps
              << " runs are missing from " << config->out_dir
              << "/runs; the tables cover only the runs that have finished (exit status "
              << kExitIncomplete << ")\n";
    *exit_code = kExitIncomplete;
  }
  return Status::Ok();
}

}  // namespace

namespace {

// What the study runs: a preset, the maps, the budget, the teams, the strategies and their weights.
void AddWhatRunsOptions(CLI::App* sub, StudyArgs& args) {
  sub->add_flag("--paper", args.paper,
                "The paper's full set: 100 maps; spiral; PtP and SBS at 1, 2, 4, 8, 16 agents; "
                "SBS at 4 agents on each obstacle set; windowed fields, own-percentile CA, "
                "square spiral, a spread start, the tuned current-goal weight, PtP "
                "along straight lines (docs/study.md)");
  sub->add_flag("--factorial", args.factorial,
                "Parameter selection: SBS, 1 agent, S-curve maps, every combination of --levels "
                "for the five score weights");
  sub->add_flag("--ablation", args.ablation,
                "From --paper's set with the first readings, change one reading at a time (and "
                "the combination judged most faithful); writes OUT/<variant>/ and OUT/claims.md");
  sub->add_option(
         "--ablation-set", args.ablation_set,
         "With --ablation: readings (the fields, CA, spiral, time, kriging, from the first "
         "readings) or team (current-goal weight, start, PtP route, roughness, from "
         "--paper's other readings)")
      ->capture_default_str();
  sub->add_option("--config", args.config_file, "Study configuration as JSON (see docs/study.md)");
  sub->add_option("--maps", args.maps, "Number of synthetic maps")->capture_default_str();
  sub->add_option("--seed", args.seed, "Seed of the maps")->capture_default_str();
  sub->add_option("--steps", args.steps, "Step budget over all agents (N agents take B/N each)")
      ->capture_default_str();
  sub->add_option("--agents", args.agents, "Agent counts")->capture_default_str();
  sub->add_option("--strategies", args.strategies, "Strategies: " + search::StrategyNameList())
      ->capture_default_str();
  sub->add_option("--with", args.with,
                  "Add these strategies, at each --agents count on the open field, to the runs "
                  "of --paper, --config or the other flags (e.g. coverage,max-variance)");
  sub->add_option("--obstacles", args.obstacles,
                  "Obstacle sets: none, edge_block, blocks, corridor, file:PATH")
      ->capture_default_str();
  sub->add_option("--weights", args.weights,
                  "SBS weights expected_value,uncertainty,prefer_center,prefer_closeness,"
                  "prefer_current_goal,step_cost (default: the paper's for each agent count)");
  sub->add_option("--goal-weight-sweep", args.goal_weight_sweep,
                  "Sweep SBS's current-goal weight: every --agents count with each of these "
                  "weights; writes OUT/goal_weight_sweep.md with each team size's best weight");
  sub->add_option("--levels", args.levels, "Weight levels of --factorial")->capture_default_str();
  sub->add_option("--step-cost", args.step_cost, "Step cost of --factorial")->capture_default_str();
}

// The readings of the paper's ambiguous points, the fields, time and kriging (docs/study.md).
void AddReadingOptions(CLI::App* sub, StudyArgs& args) {
  sub->add_option("--rebuild-tolerance", args.rebuild_tolerance,
                  "Kriging refit policy: rebuild the maps when the fitted variogram moves by "
                  "more than this fraction")
      ->capture_default_str();
  sub->add_option("--partition", args.partition,
                  "Voronoi distance: walking (around obstacles) or euclidean")
      ->capture_default_str();
  sub->add_option("--partition-scope", args.partition_scope,
                  "scores: goal and route stay in the agent's region; goal: only the goal does")
      ->capture_default_str();
  sub->add_option("--separation-cells", args.separation_cells,
                  "Goals nearer than this to another agent's goal or route are penalised (cells)")
      ->capture_default_str();
  sub->add_option("--separation-penalty", args.separation_penalty,
                  "Score taken off a goal on another agent's route (0: no penalty)")
      ->capture_default_str();
  sub->add_option("--ptp-goal", args.ptp_goal,
                  "PtP goal choice: sbs (SBS's score, current-goal term included) or "
                  "no-current-goal")
      ->capture_default_str();
  sub->add_option("--map-transform", args.map_transform, "none or scurve");
  sub->add_option("--field-generator", args.field_generator,
                  "fBm correction term: linear (exact), product (Kroese & Botev's listing) or "
                  "window (linear, cut from a field --window-factor times larger)")
      ->capture_default_str();
  sub->add_option("--window-factor", args.window_factor,
                  "With --field-generator window: how many times wider the generated field is")
      ->capture_default_str();
  sub->add_option("--ca-threshold", args.ca_threshold,
                  "CAX threshold: truth (the truth's percentile for both maps) or own (each "
                  "map's own percentile)")
      ->capture_default_str();
  sub->add_option("--spiral", args.spiral,
                  "Spiral coverage: inscribed (stops at the inscribed circle) or square (reaches "
                  "the corners)")
      ->capture_default_str();
  sub->add_option("--start", args.start,
                  std::string("Start cells: ") + search::StartRuleNames() +
                      " (ring:R: N points on a circle of R cells around the centre)")
      ->capture_default_str();
  sub->add_option("--goal-weight", args.goal_weight,
                  "SBS's current-goal weight by team size: tuned (the sweep's table, "
                  "docs/study.md), paper (10 for 1–2 agents, 1 for 4+), fixed:W or "
                  "table:N=W,N=W,…")
      ->capture_default_str();
  sub->add_option("--ptp-route", args.ptp_route,
                  "PtP's way to its goal: astar (uniform-cost A*) or line (the straight line, A* "
                  "where it is blocked)")
      ->capture_default_str();
  sub->add_option("--hurst", args.hurst, "Hurst exponent of the synthetic fields (0, 1)")
      ->capture_default_str();
  sub->add_option("--time", args.time,
                  "lockstep (Algorithm 1) or async (each agent at its own seeded speed)")
      ->capture_default_str();
  sub->add_option("--speed-spread", args.speed_spread,
                  "With --time async: each agent's speed is 1 × (1 ± spread), uniform")
      ->capture_default_str();
  sub->add_option("--lockstep-kriging", args.lockstep_kriging,
                  "Lockstep time krigs once per step with all its readings (step, Algorithm 1) or "
                  "after every reading (reading, the study's first reading)")
      ->capture_default_str();
  sub->add_option("--local-from", args.local_from,
                  "Krige a run in a moving neighbourhood from this many readings on (0: not by "
                  "count), as the live kriging service does")
      ->capture_default_str();
  sub->add_option("--global-max-mb", args.global_max_mb,
                  "...or once the global engine would hold more than this many MB (0: not by "
                  "memory)")
      ->capture_default_str();
  sub->add_option("--nmax", args.nmax, "Locations per cell in the moving neighbourhood")
      ->check(CLI::Range(size_t{1}, geostat::NeighbourhoodOptions::kMaxNeighbours))
      ->capture_default_str();
}

// Where the results go, and the ways to run part of a study.
void AddOutputOptions(CLI::App* sub, StudyArgs& args) {
  sub->add_option("--jobs", args.jobs, "Parallel runs (0: one per core)")->capture_default_str();
  sub->add_option("--out", args.out, "Output folder (runs, curves, tables, plots, report)")
      ->capture_default_str();
  sub->add_option("--dump", args.dump,
                  "Folder for each run's truth and reconstruction at each milestone "
                  "(x,y,truth,estimate)");
  sub->add_flag("--report-only", args.report_only,
                "Merge the runs in --out (of every shard) into the tables, plots and report; "
                "exit status 3 when runs are missing");
  sub->add_option("--shard", args.shard,
                  "Run only shard I of N (I/N, 0 ≤ I < N): a fixed, balanced part of the runs, so "
                  "N processes or cluster tasks share one --out without a coordinator");
  sub->add_flag("--dry-run", args.dry_run,
                "Print the number of runs and the CPU-hours they will take, from a short timing "
                "sample; writes nothing");
  sub->add_option("--sample", args.sample, "Runs timed by --dry-run")->capture_default_str();
}

}  // namespace

void RegisterStudyCommand(CLI::App& app, CommandContext& context) {
  auto args = std::make_shared<StudyArgs>();
  CLI::App* sub = app.add_subcommand(
      "study", "The paper's simulation study: spiral, PtP and SBS on synthetic fields");
  AddWhatRunsOptions(sub, *args);
  AddReadingOptions(sub, *args);
  AddOutputOptions(sub, *args);
  sub->callback([args, sub, &context] {
    int exit_code = 0;
    const Status status = RunStudyCommand(*args, *sub, &exit_code);
    context.exit_code = status.ok() ? exit_code : ReportStatus("study", status);
  });
}

}  // namespace bionic::cli
