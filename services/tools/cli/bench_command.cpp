// `bionic bench`: benchmarks that print figures (they are not tests and assert nothing).
#include <iostream>

#include "bench/flood_bench.h"
#include "bench/gateway_bench.h"
#include "bench/kriging_bench.h"
#include "bench/latency_bench.h"
#include "bench/planner_bench.h"
#include "bench/season_bench.h"
#include "cli/command.h"
#include "cli/parse.h"

namespace bionic::cli {

namespace {

void AddKrigingBench(CLI::App* bench, CommandContext& context) {
  auto kriging = std::make_shared<bench::KrigingBenchOptions>();
  auto grid = std::make_shared<std::string>("100x100");
  auto sizes = std::make_shared<std::string>("200,800,1600");
  auto model = std::make_shared<std::string>("spherical");
  CLI::App* k = bench->add_subcommand(
      "kriging", "Full recompute, add-one-point, variogram fit, memory, and a live session");
  k->add_option("--grid", *grid, "Grid size in 1 m cells, WxH")->capture_default_str();
  k->add_option("--sizes", *sizes, "Numbers of readings, comma-separated")->capture_default_str();
  k->add_option("--session", kriging->session_readings,
                "Readings in the live-session run (0 skips it)")
      ->capture_default_str();
  k->add_option("--repeats", kriging->repeats, "Runs per timing (the median is shown)")
      ->capture_default_str();
  k->add_option("--threads", kriging->threads, "Worker threads (0: one per core)")
      ->capture_default_str();
  k->add_option("--seed", kriging->seed, "Seed of the synthetic readings")->capture_default_str();
  k->add_option("--model", *model,
                "Variogram model fitted: spherical, exponential, gaussian, matern or stable")
      ->capture_default_str();
  k->add_option("--dump-points", kriging->dump_dir,
                "Directory to write the readings and fitted models to (for the gstat reference, "
                "tests/bench/gstat_reference.R)");
  k->callback([kriging, grid, sizes, model, &context] {
    Status status = ParseGridSize(*grid, &kriging->grid.width, &kriging->grid.height);
    if (status.ok()) {
      StatusOr<geostat::ModelType> type = geostat::ParseModelType(*model);
      if (type.ok()) kriging->model = *type;
      status = type.status();
    }
    if (status.ok()) {
      StatusOr<std::vector<int>> list = ParseIntList(*sizes, "--sizes");
      if (list.ok()) {
        kriging->sizes = *list;
        status = bench::RunKrigingBench(*kriging, std::cout);
      } else {
        status = list.status();
      }
    }
    context.exit_code = ReportStatus("bench kriging", status);
  });
}

void AddLatencyBench(CLI::App* bench, CommandContext& context) {
  auto latency = std::make_shared<bench::LatencyBenchOptions>();
  auto agents = std::make_shared<std::string>("4,16");
  auto at = std::make_shared<std::string>("100,800");
  CLI::App* l = bench->add_subcommand(
      "latency", "Reading-to-next-goal latency through the services, and their memory");
  l->add_option("--agents", *agents, "Agent counts")->capture_default_str();
  l->add_option("--at", *at, "Numbers of readings at which to time round trips")
      ->capture_default_str();
  l->add_option("--samples", latency->samples, "Round trips timed at each point")
      ->capture_default_str();
  l->add_option("--grid", latency->grid_cells, "Cells on a side (1 m cells)")
      ->capture_default_str();
  l->add_flag("--off-centre", latency->off_centre,
              "Readings anywhere in their cells, like GPS positions (default: at cell centres)");
  l->callback([latency, agents, at, &context] {
    StatusOr<std::vector<int>> a = ParseIntList(*agents, "--agents");
    StatusOr<std::vector<int>> n = ParseIntList(*at, "--at");
    Status status = a.ok() ? n.status() : a.status();
    if (status.ok()) {
      latency->agents = *a;
      latency->at_readings = *n;
      status = bench::RunLatencyBench(*latency, std::cout);
    }
    context.exit_code = ReportStatus("bench latency", status);
  });
}

void AddFloodBench(CLI::App* bench, CommandContext& context) {
  auto flood = std::make_shared<bench::FloodBenchOptions>();
  CLI::App* f = bench->add_subcommand(
      "flood", "An honest session's round trips alone and beside a session that floods readings");
  f->add_option("--honest-agents", flood->honest_agents, "Agents of the honest session")
      ->capture_default_str();
  f->add_option("--samples", flood->samples,
                "Honest round trips timed alone (beside the flood: all, at least this many)")
      ->capture_default_str();
  f->add_option("--pause-ms", flood->honest_pause_ms,
                "An honest agent's walk between its goal and its next reading (ms)")
      ->capture_default_str();
  f->add_option("--readings", flood->flood_readings, "Readings the flood sends")
      ->capture_default_str();
  f->add_option("--grid", flood->flood_grid_cells, "Flood grid cells on a side (4 m cells)")
      ->capture_default_str();
  f->add_option("--rate", flood->flood_rate_per_s, "Flood readings per second at most")
      ->capture_default_str();
  f->add_option("--flood-agents", flood->flood_agents, "Agents the flood's readings come from")
      ->capture_default_str();
  f->add_option("--alone-s", flood->alone_s,
                "Seconds the honest session is timed alone (0: as long as the flood is sent)")
      ->capture_default_str();
  f->add_option("--map-mb-per-s", flood->map_mb_per_s,
                "The kriging service's --map-mb-per-s (negative: its default)")
      ->capture_default_str();
  f->callback([flood, &context] {
    context.exit_code = ReportStatus("bench flood", bench::RunFloodBench(*flood, std::cout));
  });
}

void AddGatewayBench(CLI::App* bench, CommandContext& context) {
  auto gateway = std::make_shared<bench::GatewayBenchOptions>();
  auto plain = std::make_shared<bool>(false);
  auto no_planning = std::make_shared<bool>(false);
  CLI::App* g = bench->add_subcommand(
      "gateway", "Phones and dashboards on loopback against the gateway; checks nothing is lost");
  g->add_option("--phones", gateway->phones, "Phones, each with its own event stream")
      ->capture_default_str();
  g->add_option("--readings", gateway->readings_per_phone, "Readings each phone posts")
      ->capture_default_str();
  g->add_option("--dashboards", gateway->dashboards, "Dashboards following every reading")
      ->capture_default_str();
  g->add_option("--grid", gateway->grid_cells, "Cells on a side")->capture_default_str();
  g->add_option("--timeout", gateway->timeout_s,
                "Seconds for events, goals and storage to catch up after the last post")
      ->capture_default_str();
  g->add_option("--domain", gateway->domain_id, "DDS domain (default: one from the process id)");
  g->add_flag("--plain", *plain, "Phones over plain HTTP (default: HTTPS, as in the field)");
  g->add_flag("--no-planning", *no_planning, "Only the recorder behind the gateway");
  g->callback([gateway, plain, no_planning, &context] {
    gateway->https = !*plain;
    gateway->planning = !*no_planning;
    context.exit_code = ReportStatus("bench gateway", bench::RunGatewayBench(*gateway, std::cout));
  });
}

void AddPlannerBench(CLI::App* bench, CommandContext& context) {
  auto planner = std::make_shared<bench::PlannerBenchOptions>();
  auto planner_agents = std::make_shared<std::string>("1,4,16");
  CLI::App* p = bench->add_subcommand(
      "planner", "Cost of one agent's plan (score, partition, goal, route) by agent count");
  p->add_option("--agents", *planner_agents, "Agent counts")->capture_default_str();
  p->add_option("--steps", planner->steps, "Time steps timed per agent count")
      ->capture_default_str();
  p->add_option("--grid", planner->grid_cells, "Cells on a side")->capture_default_str();
  p->add_option("--seed", planner->seed, "Seed of the field and the readings")
      ->capture_default_str();
  p->callback([planner, planner_agents, &context] {
    StatusOr<std::vector<int>> a = ParseIntList(*planner_agents, "--agents");
    Status status = a.status();
    if (status.ok()) {
      planner->agents = *a;
      status = bench::RunPlannerBench(*planner, std::cout);
    }
    context.exit_code = ReportStatus("bench planner", status);
  });
}

void AddSeasonBench(CLI::App* bench, CommandContext& context) {
  auto season = std::make_shared<bench::SeasonBenchOptions>();
  auto season_ended = std::make_shared<std::string>("1000");
  CLI::App* s = bench->add_subcommand(
      "season", "The gateway's restart with a season of ended sessions in its store, and none");
  s->add_option("--ended", *season_ended,
                "Ended sessions in the store, one run each (after one with none)")
      ->capture_default_str();
  s->add_option("--readings", season->readings, "Readings per session")->capture_default_str();
  s->add_option("--repeats", season->repeats, "Restarts timed per run (the median is shown)")
      ->capture_default_str();
  s->add_option("--dir", season->dir, "Where the stores are built")->capture_default_str();
  s->callback([season, season_ended, &context] {
    StatusOr<std::vector<int>> e = ParseIntList(*season_ended, "--ended");
    Status status = e.status();
    if (status.ok()) {
      season->ended = *e;
      status = bench::RunSeasonBench(*season, std::cout);
    }
    context.exit_code = ReportStatus("bench season", status);
  });
}

}  // namespace

void RegisterBenchCommand(CLI::App& app, CommandContext& context) {
  CLI::App* bench = app.add_subcommand("bench", "Benchmarks (print timings; assert nothing)");
  bench->require_subcommand(1);
  AddKrigingBench(bench, context);
  AddLatencyBench(bench, context);
  AddFloodBench(bench, context);
  AddGatewayBench(bench, context);
  AddPlannerBench(bench, context);
  AddSeasonBench(bench, context);
}

}  // namespace bionic::cli
