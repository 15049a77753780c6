// The services, each a subcommand run as its own process: kriging, planner, recorder,
// simagent. Each only parses flags, joins DDS and runs its node until SIGINT/SIGTERM.
#include <memory>

#include "cli/command.h"
#include "cli/dds_flags.h"
#include "cli/parse.h"
#include "core/data_dir.h"
#include "core/log.h"
#include "core/shutdown.h"
#include "kriging/kriging_node.h"
#include "planner/planner_node.h"
#include "recorder/recorder_node.h"
#include "session/session_spec.h"
#include "simagent/simagent_node.h"

namespace bionic::cli {
namespace {

// Joins DDS as `name` and runs `node` until a shutdown signal.
template <typename Run>
int RunService(const std::string& name, const DdsFlags& flags, const Run& node) {
  SetLogComponent(name);
  InstallShutdownHandlers();
  StatusOr<dds::DdsOptions> options = ResolveDds(flags, name);
  if (!options.ok()) return ReportStatus(name, options.status());
  auto participant = dds::Participant::Create(*options);
  if (!participant.ok()) return ReportStatus(name, participant.status());
  return ReportStatus(name, node(**participant, [] { return ShutdownRequested(); }));
}

void RegisterKrigingCommand(CLI::App& app, CommandContext& context) {
  auto flags = std::make_shared<DdsFlags>();
  auto options = std::make_shared<kriging::KrigingServiceOptions>();
  auto shard = std::make_shared<std::string>("auto");
  CLI::App* sub = app.add_subcommand(
      "kriging", "Service: kriges each session's readings into MapEstimate after every reading");
  AddDdsFlags(sub, flags.get());
  sub->add_option("--shard", *shard,
                  "I/N: serve exactly the sessions whose hash modulo N is I, with no takeover; "
                  "auto: share the sessions with the other instances heard on DDS, and take "
                  "over those of an instance that falls silent")
      ->capture_default_str();
  sub->add_option("--id", options->service.instance_id,
                  "Instance name; instances share sessions by it, so give each its own")
      ->capture_default_str();
  sub->add_option("--takeover-after-ms", options->ownership.takeover_after_ms,
                  "Take over the sessions of an instance not heard for this long (0: never)")
      ->capture_default_str();
  sub->add_option("--rebuild-tolerance", options->service.rebuild_tolerance,
                  "Rebuild the maps when the fitted variogram moves by more than this fraction")
      ->capture_default_str();
  sub->add_option("--threads", options->service.threads, "Threads per map update (0: all cores)")
      ->capture_default_str();
  sub->add_option("--local-from", options->service.local.from_readings,
                  "Krige a session in a moving neighbourhood from this many readings on (0: not "
                  "by count)")
      ->capture_default_str();
  sub->add_option_function<size_t>(
      "--global-max-mb",
      [options](size_t mb) { options->service.local.max_global_bytes = mb << 20; },
      "...or once the global engine would hold more than this many MB (0: not by memory); "
      "default 256");
  sub->add_option("--nmax", options->service.local.neighbourhood.nmax,
                  "Locations per cell in the moving neighbourhood, as gstat's nmax")
      ->check(CLI::Range(size_t{1}, geostat::NeighbourhoodOptions::kMaxNeighbours))
      ->capture_default_str();
  sub->add_option("--map-mb-per-s", options->service.map_mb_per_s,
                  "A session's maps go out at most this many MB a second: a big map waits after "
                  "the one before, and its session's next update starts to end by then "
                  "(0: no pacing)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  sub->add_option("--pending-timeout-ms", options->service.pending_timeout_ms,
                  "How long readings for an unknown session wait for its configuration")
      ->capture_default_str();
  sub->callback([flags, options, shard, &context] {
    options->service.assignment = kriging::Assignment::kRendezvous;
    if (*shard != "auto") {
      const size_t slash = shard->find('/');
      char* end = nullptr;
      if (slash == std::string::npos) {
        context.exit_code =
            ReportStatus("kriging", Status::InvalidArgument("--shard must be I/N or auto"));
        return;
      }
      options->service.assignment = kriging::Assignment::kShard;
      options->service.shard = static_cast<uint32_t>(std::strtoul(shard->c_str(), &end, 10));
      options->service.shards =
          static_cast<uint32_t>(std::strtoul(shard->c_str() + slash + 1, &end, 10));
    }
    context.exit_code = RunService("kriging", *flags, [&](dds::Participant& p, auto stop) {
      return kriging::RunKrigingNode(p, *options, stop);
    });
  });
}

void RegisterPlannerCommand(CLI::App& app, CommandContext& context) {
  auto flags = std::make_shared<DdsFlags>();
  auto options = std::make_shared<planner::PlannerServiceOptions>();
  auto timeout_s =
      std::make_shared<double>(static_cast<double>(session::kAgentSilenceTimeoutMs) / 1000.0);
  CLI::App* sub = app.add_subcommand(
      "planner", "Service: answers each reading with the agent's next waypoint and goal");
  AddDdsFlags(sub, flags.get());
  sub->add_option("--agent-timeout", *timeout_s,
                  "Seconds without news after which an agent leaves the partition")
      ->capture_default_str();
  sub->add_option("--id", options->instance_id, "Instance name")->capture_default_str();
  sub->callback([flags, options, timeout_s, &context] {
    options->service.agent_timeout_ms = static_cast<int64_t>(*timeout_s * 1000.0);
    context.exit_code = RunService("planner", *flags, [&](dds::Participant& p, auto stop) {
      return planner::RunPlannerNode(p, *options, stop);
    });
  });
}

void RegisterRecorderCommand(CLI::App& app, CommandContext& context) {
  auto flags = std::make_shared<DdsFlags>();
  auto options = std::make_shared<recorder::RecorderOptions>();
  CLI::App* sub = app.add_subcommand(
      "recorder", "Service: records every topic into the SQLite store and republishes it");
  AddDdsFlags(sub, flags.get());
  sub->add_option("--store", options->store_path, "SQLite store (default: the data directory)");
  sub->add_option("--id", options->instance_id, "Instance name")->capture_default_str();
  sub->callback([flags, options, &context] {
    if (options->store_path.empty()) options->store_path = DefaultStorePath();
    context.exit_code = RunService("recorder", *flags, [&](dds::Participant& p, auto stop) {
      return recorder::RunRecorderNode(p, *options, stop);
    });
  });
}

void RegisterSimagentCommand(CLI::App& app, CommandContext& context) {
  auto flags = std::make_shared<DdsFlags>();
  auto options = std::make_shared<simagent::SimAgentNodeOptions>();
  auto value_range = std::make_shared<std::string>();
  CLI::App* sub = app.add_subcommand(
      "simagent", "Simulated people with sensors in a session, in place of phones");
  AddDdsFlags(sub, flags.get());
  sub->add_option("--session", options->session_id, "Session to join")->required();
  sub->add_option("--agents", options->swarm.agents, "Number of agents")->capture_default_str();
  sub->add_option("--prefix", options->swarm.agent_prefix, "Agents are PREFIX-1 … PREFIX-N")
      ->capture_default_str();
  sub->add_option("--seed", options->swarm.seed, "Seed of the field and the agents")
      ->capture_default_str();
  sub->add_option("--start", options->swarm.start,
                  "Where the agents start: centre, spread, edges, random or file:PATH")
      ->capture_default_str();
  sub->add_option("--speed", options->swarm.speed_m_s, "Mean walking speed, m/s")
      ->capture_default_str();
  sub->add_option("--gps-noise", options->swarm.gps_noise_m, "GPS noise per coordinate, m")
      ->capture_default_str();
  sub->add_option("--sensor-noise", options->swarm.sensor_noise, "Reading noise, value units")
      ->capture_default_str();
  sub->add_option("--time-scale", options->time_scale, "Simulated seconds per wall second")
      ->capture_default_str();
  sub->add_option("--value-range", *value_range,
                  "MIN,MAX of the simulated truth (default: the session's value range)");
  sub->callback([flags, options, value_range, &context] {
    if (!value_range->empty()) {
      const Status s = ParsePair(*value_range, "--value-range", &options->swarm.truth_min,
                                 &options->swarm.truth_max);
      if (!s.ok()) {
        context.exit_code = ReportStatus("simagent", s);
        return;
      }
    }
    context.exit_code = RunService("simagent", *flags, [&](dds::Participant& p, auto stop) {
      return simagent::RunSimAgentNode(p, *options, stop);
    });
  });
}

}  // namespace

void RegisterServiceCommands(CLI::App& app, CommandContext& context) {
  RegisterKrigingCommand(app, context);
  RegisterPlannerCommand(app, context);
  RegisterRecorderCommand(app, context);
  RegisterSimagentCommand(app, context);
}

}  // namespace bionic::cli
