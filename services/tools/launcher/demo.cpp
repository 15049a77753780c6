#include "launcher/demo.h"

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <map>
#include <optional>
#include <set>
#include <thread>

#include "core/clock.h"
#include "core/data_dir.h"
#include "core/env.h"
#include "core/log.h"
#include "core/options_check.h"
#include "core/shutdown.h"
#include "core/subprocess.h"
#include "dds/participant.h"
#include "dds/service_pump.h"
#include "fields/fbm.h"
#include "launcher/supervisor.h"
#include "metrics/map_metrics.h"
#include "session/map_subscription.h"
#include "session/session_spec.h"

namespace bionic::launcher {

namespace fs = std::filesystem;

bool DemoOptions::IsValid(std::string* error) const {
  return OptionsCheck("DemoOptions", error)
      .Range("agents", agents, 1, 64)
      .AtLeast("duration_s", duration_s, 0)
      .That(time_scale > 0 && time_scale <= 1000, "time_scale", "must be in (0, 1000]")
      .Range("grid_cells", grid_cells, 5, 200)
      .ok();
}

namespace {

std::string SessionName() {
  char buffer[64];
  const std::time_t now = std::time(nullptr);
  std::tm utc{};
  gmtime_r(&now, &utc);
  std::strftime(buffer, sizeof buffer, "demo-%Y%m%d-%H%M%S", &utc);
  return buffer;
}

struct AgentLine {
  uint32_t readings = 0;
  msg::GoalAssignment goal;
  bool has_goal = false;
};

// The simulated truth, the field the agents sample: a 0.05–0.45 VWC landscape.
constexpr double kTruthMin = 0.05, kTruthMax = 0.45;

// The session: created here, like the gateway does for a field team.
StatusOr<msg::SessionConfig> DemoSession(const DemoOptions& options,
                                         const std::string& session_id) {
  session::SessionSpec spec;
  spec.session_id = session_id;
  spec.revision = 1;
  spec.origin_lat_deg = options.origin_lat_deg;
  spec.origin_lon_deg = options.origin_lon_deg;
  spec.grid.width = spec.grid.height = options.grid_cells;
  spec.grid.cell_size_m = options.cell_size_m;
  spec.obstacles = fields::ObstacleMask::None(options.grid_cells, options.grid_cells);
  BIONIC_RETURN_IF_ERROR(search::LookUpStrategy(options.strategy).status());
  spec.strategy = options.strategy;
  spec.weights = search::SbsWeights::PaperDefaults(options.agents);
  spec.auto_goal_weight = true;
  spec.value_min = 0.0;
  spec.value_max = 0.7;  // TEROS-12 mineral-soil VWC range, m³/m³
  msg::SessionConfig config = session::ConfigFromSpec(spec);
  config.name("Simulated demo");
  config.variable("vwc");
  config.unit("m3/m3");
  config.created_unix_ms(NowUnixMs());
  return config;
}

// What the demo follows of its session, as a node does: maps, goals and readings, scored
// against the simulated truth.
class DemoWatch {
 public:
  explicit DemoWatch(std::string session_id) : session_id_(std::move(session_id)) {}

  void Follow(dds::ServicePump& pump) {
    session::OnMaps(pump, &maps_, [this](const msg::MapEstimate& map, const node::SampleMeta&) {
      if (map.session_id() != session_id_) return;
      if (!have_map_ || map.version() > latest_.version()) {
        latest_ = map;
        have_map_ = true;
        if (scorer_ && latest_.estimate().size() == truth_.size())
          score_ = scorer_->Score(latest_.estimate());
      }
    });
    pump.On<msg::GoalAssignment>([this](auto& s) {
      if (!s.meta.valid_data || s.data.session_id() != session_id_) return;
      AgentLine& a = agents_[s.data.agent_id()];
      if (!a.has_goal || s.data.seq() > a.goal.seq()) {
        a.goal = s.data;
        a.has_goal = true;
      }
    });
    pump.On<msg::Measurement>([this](auto& s) {
      if (!s.meta.valid_data || s.data.session_id() != session_id_) return;
      if (reading_ids_.insert(s.data.measurement_id()).second) {
        AgentLine& a = agents_[s.data.agent_id()];
        a.readings = std::max(a.readings, s.data.agent_seq());
      }
    });
  }

  // The truth the simulated agents sample (the same seed and grid).
  Status MakeTruth(const DemoOptions& options) {
    fields::FbmOptions fbm;
    fbm.width = fbm.height = options.grid_cells;
    StatusOr<fields::Field> field = fields::FractionalBrownianField(fbm, options.seed);
    if (!field.ok()) return field.status();
    for (double v : field->values) truth_.push_back(kTruthMin + v * (kTruthMax - kTruthMin));
    scorer_.emplace(truth_);
    return Status::Ok();
  }

  std::string ProgressLine(double elapsed_s) const {
    char line[256];
    std::snprintf(line, sizeof line,
                  "t=%4.0fs  readings %4zu  map v%-4llu  CA50 %.2f  CA90 %.2f  SSE %7.3f  "
                  "agents %zu",
                  elapsed_s, reading_ids_.size(),
                  static_cast<unsigned long long>(have_map_ ? latest_.version() : 0), score_.ca[0],
                  score_.ca[2], score_.sse, agents_.size());
    return line;
  }

  void PrintSummary(std::ostream& out, const std::string& store) const {
    out << "\nsession   " << session_id_ << "\nstore     " << store << "\nreadings  "
        << reading_ids_.size() << "\nmap       v" << (have_map_ ? latest_.version() : 0) << " ("
        << (have_map_ ? latest_.measurement_count() : 0) << " readings, variogram "
        << (have_map_ ? latest_.variogram().model() : std::string("none")) << ")\n";
    char scores[160];
    std::snprintf(scores, sizeof scores,
                  "accuracy  CA50 %.3f  CA75 %.3f  CA90 %.3f  CA95 %.3f  CA99 %.3f  SSE %.4f\n",
                  score_.ca[0], score_.ca[1], score_.ca[2], score_.ca[3], score_.ca[4], score_.sse);
    out << scores;
    for (const auto& [id, a] : agents_) {
      out << "  " << id << ": " << a.readings << " readings";
      if (a.has_goal) {
        out << ", last waypoint (" << a.goal.waypoint().col() << ", " << a.goal.waypoint().row()
            << ") toward goal (" << a.goal.goal().col() << ", " << a.goal.goal().row() << ")";
      }
      out << "\n";
    }
  }

 private:
  std::string session_id_;
  std::map<std::string, AgentLine> agents_;
  std::set<std::string> reading_ids_;
  session::MapAssembler maps_;
  msg::MapEstimate latest_;
  bool have_map_ = false;
  metrics::MapScore score_;
  std::vector<double> truth_;
  std::optional<metrics::MapScorer> scorer_;  // of the truth, once it is made
};

}  // namespace

Status RunDemo(const DemoOptions& options, std::ostream& out) {
  std::string error;
  if (!options.IsValid(&error)) return Status::InvalidArgument(error);
  InstallShutdownHandlers();

  dds::DdsOptions dds_options;
  StatusOr<int> env_domain = GetEnvInt("BIONIC_DOMAIN_ID", -1, -1, 232);
  if (!env_domain.ok()) return env_domain.status();
  dds_options.domain_id = options.domain_id >= 0 ? options.domain_id
                          : *env_domain >= 0     ? *env_domain
                                                 : 150 + static_cast<int>(getpid() % 80);
  dds_options.localhost_only = true;
  dds_options.participant_name = "demo";

  const std::string session_id = SessionName();
  const std::string store = options.store_path.empty() ? DefaultStorePath() : options.store_path;
  const std::string logs =
      options.log_dir.empty() ? DefaultDataDir() + "/logs/" + session_id : options.log_dir;
  std::error_code ec;
  fs::create_directories(fs::path(store).parent_path(), ec);
  fs::create_directories(logs, ec);
  if (ec) return Status::Unavailable("cannot create " + logs);

  StatusOr<msg::SessionConfig> made = DemoSession(options, session_id);
  if (!made.ok()) return made.status();
  msg::SessionConfig config = *made;

  const std::string exe = options.executable.empty() ? SelfExecutable() : options.executable;
  const std::vector<std::string> env = {"BIONIC_DOMAIN_ID=" + std::to_string(dds_options.domain_id),
                                        "BIONIC_DDS_LOCALHOST=1"};
  Supervisor supervisor;
  supervisor.Add({"recorder", {exe, "recorder", "--store", store}, env, logs + "/recorder.log"});
  supervisor.Add({"kriging", {exe, "kriging"}, env, logs + "/kriging.log"});
  supervisor.Add({"planner", {exe, "planner"}, env, logs + "/planner.log"});
  supervisor.Add(
      {"simagent",
       {exe, "simagent", "--session", session_id, "--agents", std::to_string(options.agents),
        "--seed", std::to_string(options.seed), "--time-scale", std::to_string(options.time_scale),
        "--value-range", "0.05,0.45", "--start", options.start},
       env,
       logs + "/simagent.log"});

  auto participant = dds::Participant::Create(dds_options);
  if (!participant.ok()) return participant.status();
  // The demo watches the session as a node does: maps, goals and readings in, the session out.
  dds::ServicePump pump(**participant);
  auto* config_writer = pump.MakeWriter<msg::SessionConfig>();
  DemoWatch watch(session_id);
  watch.Follow(pump);
  BIONIC_RETURN_IF_ERROR(pump.status());
  BIONIC_RETURN_IF_ERROR(config_writer->Write(config));

  BIONIC_RETURN_IF_ERROR(watch.MakeTruth(options));

  out << "bionic demo: session " << session_id << ", " << options.agents << " simulated agents ("
      << options.strategy << "), " << options.grid_cells << "×" << options.grid_cells
      << " cells of " << options.cell_size_m << " m, DDS domain " << dds_options.domain_id
      << " (loopback)\n"
      << "  store " << store << "\n  logs  " << logs << "\n"
      << (options.duration_s > 0
              ? "  running for " + std::to_string(static_cast<int>(options.duration_s)) + " s; "
              : "  ")
      << "Ctrl-C stops it\n";
  BIONIC_RETURN_IF_ERROR(supervisor.StartAll());

  const bool tty = isatty(STDOUT_FILENO);
  const auto start = std::chrono::steady_clock::now();
  pump.EachTurn([&] {
    for (const std::string& event : supervisor.Poll()) out << "  [" << event << "]\n";
  });
  pump.Every(std::chrono::seconds(tty ? 1 : 5), [&] {
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const std::string line = watch.ProgressLine(elapsed);
    out << (tty ? "\r" : "") << line << (tty ? "   " : "\n") << std::flush;
  });
  const auto until = start + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                 std::chrono::duration<double>(options.duration_s));
  BIONIC_RETURN_IF_ERROR(pump.Run(
      [&] {
        return ShutdownRequested() ||
               (options.duration_s > 0 && std::chrono::steady_clock::now() >= until);
      },
      std::chrono::milliseconds(200)));
  if (tty) out << "\n";
  out << "stopping the services…\n" << std::flush;
  // The people first, so that the recorder stores their leaving; then the session is marked
  // finished, so that a later `bionic up` on the same store does not bring it back.
  supervisor.Stop("simagent");
  config.revision(config.revision() + 1);
  config.active(false);
  const Status finished = config_writer->Write(config);
  if (!finished.ok() || !config_writer->WaitForAcknowledgments(std::chrono::seconds(5)).ok()) {
    BIONIC_LOG(Warning) << "the store may still list " << session_id << " as active";
  }
  supervisor.StopAll();

  watch.PrintSummary(out, store);
  if (supervisor.restarts() > 0) out << "service restarts: " << supervisor.restarts() << "\n";
  out << "export it with: bionic export --session " << session_id << " --format geojson\n";
  return Status::Ok();
}

}  // namespace bionic::launcher
