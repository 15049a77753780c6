#include "bench/flood_bench.h"

#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <thread>

#include "bench/loopback_participant.h"
#include "core/clock.h"
#include "core/random.h"
#include "core/subprocess.h"
#include "dds/participant.h"
#include "dds/wakeup.h"
#include "session/session_spec.h"
#include "session/square_session.h"

namespace bionic::bench {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

double ResidentMb(pid_t pid, const char* field) {
  std::ifstream status("/proc/" + std::to_string(pid) + "/status");
  const std::string key = std::string(field) + ":";
  for (std::string line; std::getline(status, line);) {
    if (line.rfind(key, 0) == 0) return std::atof(line.c_str() + key.size()) / 1024.0;
  }
  return 0.0;
}

double Ms(Clock::duration d) { return std::chrono::duration<double, std::milli>(d).count(); }

double Percentile(std::vector<double> v, double p) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  return v[static_cast<size_t>(p * static_cast<double>(v.size() - 1))];
}

msg::Measurement Reading(const session::SessionSpec& spec, const std::string& agent, uint32_t seq,
                         double x, double y) {
  msg::Measurement m;
  m.session_id(spec.session_id);
  m.agent_id(agent);
  m.agent_seq(seq);
  m.measurement_id(agent + "-" + std::to_string(seq));
  m.taken_unix_ms(NowUnixMs());
  m.published_unix_ms(NowUnixMs());
  int col = 0, row = 0;
  spec.grid.CellOf(x, y, &col, &row);
  m.position().east_m(x);
  m.position().north_m(y);
  m.position().col(col);
  m.position().row(row);
  m.value(0.5 + 0.3 * std::sin(x / 130.0) * std::cos(y / 90.0));
  m.vwc_m3m3(std::nan(""));
  m.temperature_c(std::nan(""));
  m.ec_us_cm(std::nan(""));
  m.source("bench");
  return m;
}

struct HonestAgent {
  std::string id;
  int col = 0, row = 0;
  uint32_t seq = 0;
  Clock::time_point sent;
  Clock::time_point next;  // when it sends its next reading, once `due`
  bool due = false;
  bool waiting = false;
  bool mapped = false;  // a map of the honest session holds its newest reading
};

// What one phase measures, and the flood it sends.
struct Phase {
  bool flooding = false;
  Clock::time_point started;
  std::vector<double> round_trips, honest_maps;  // ms
  int flood_sent = 0;
  std::vector<Clock::time_point> flood_sent_at;
  size_t flood_mapped = 0;  // readings covered by the newest flood map seen
  bool timed_enough = false;
  bool walking = true;  // the honest agents send more readings
};

// One run: the kriging and planner processes, this process's DDS ends, the honest session and
// the flood's, their agents. Phase 1 times the honest session alone, phase 2 beside the flood.
class FloodRun {
 public:
  explicit FloodRun(const FloodBenchOptions& options)
      : options_(options),
        honest_sessions_{session::SquareSession("honest-alone", options.honest_grid_cells, 1.0,
                                                options.honest_agents),
                         session::SquareSession("honest", options.honest_grid_cells, 1.0,
                                                options.honest_agents)},
        flood_(
            session::SquareSession("flood", options.flood_grid_cells, 4.0, options.flood_agents)),
        random_(options.seed) {}

  Status Start(std::ostream& out);
  Status RunPhase(bool flooding, std::ostream& out);
  // The services' memory, then stops them and removes their logs.
  void Finish(std::ostream& out);

 private:
  Status Announce();
  Status SendHonest(HonestAgent& a);
  // The agents whose walk to their goal is over send their next reading.
  Status SendDueHonest(Phase& phase);
  Status SendDueFlood(Phase& phase);
  void TakeMaps(Phase& phase);
  // The flood readings a map counts, and the honest readings it names, are now mapped.
  void NoteMap(const msg::MapEstimate& map, Phase& phase);
  Status TakeGoals(Phase& phase);
  void Print(const Phase& phase, std::ostream& out) const;

  const FloodBenchOptions options_;
  // The honest session of each phase: two of the same size and pace, so that both phases time
  // a session that grows alike.
  const std::array<session::SessionSpec, 2> honest_sessions_;
  const session::SessionSpec flood_;
  const session::SessionSpec* honest_ = &honest_sessions_[0];  // the phase's
  fs::path dir_;
  std::unique_ptr<Subprocess> kriging_, planner_;
  // Before the readers whose callbacks signal it, so that it outlives them.
  dds::Wakeup wakeup_;
  std::unique_ptr<dds::Participant> participant_;
  std::unique_ptr<dds::Writer<msg::SessionConfig>> configs_;
  std::unique_ptr<dds::Writer<msg::Measurement>> readings_;
  std::unique_ptr<dds::Writer<msg::AgentState>> states_;
  std::unique_ptr<dds::Reader<msg::GoalAssignment>> goals_;
  std::unique_ptr<dds::Reader<msg::MapEstimate>> maps_;
  std::unique_ptr<dds::Reader<msg::MapPatch>> patches_;
  Random random_;
  std::vector<HonestAgent> team_;
  std::vector<std::string> flooders_;
  std::vector<double> flood_latency_;  // ms, over the whole run
  double kriging_peak_ = 0.0, planner_peak_ = 0.0;
};

Status FloodRun::Start(std::ostream& out) {
  const std::string exe = options_.executable.empty() ? SelfExecutable() : options_.executable;
  dir_ = fs::temp_directory_path() / ("bionic_flood_" + std::to_string(getpid()));
  fs::create_directories(dir_);
  const int domain =
      options_.domain_id >= 0 ? options_.domain_id : 200 + static_cast<int>(getpid() % 30);
  const std::vector<std::string> env = {"BIONIC_DOMAIN_ID=" + std::to_string(domain),
                                        "BIONIC_DDS_LOCALHOST=1", "BIONIC_LOG_LEVEL=warning"};
  std::vector<std::string> kriging = {exe, "kriging"};
  if (options_.map_mb_per_s >= 0.0) {
    kriging.insert(kriging.end(), {"--map-mb-per-s", std::to_string(options_.map_mb_per_s)});
  }
  kriging_ = std::make_unique<Subprocess>(kriging, env, (dir_ / "kriging.log").string());
  planner_ = std::make_unique<Subprocess>(std::vector<std::string>{exe, "planner"}, env,
                                          (dir_ / "planner.log").string());
  auto participant = LoopbackParticipant(domain, "flood-bench");
  if (!participant.ok()) return participant.status();
  participant_ = std::move(participant).value();
  auto configs = participant_->CreateWriter<msg::SessionConfig>();
  auto readings = participant_->CreateWriter<msg::Measurement>();
  auto states = participant_->CreateWriter<msg::AgentState>();
  auto goals = participant_->CreateReader<msg::GoalAssignment>();
  auto maps = participant_->CreateReader<msg::MapEstimate>();
  auto patches = participant_->CreateReader<msg::MapPatch>();
  for (const Status& s : {configs.status(), readings.status(), states.status(), goals.status(),
                          maps.status(), patches.status()}) {
    BIONIC_RETURN_IF_ERROR(s);
  }
  configs_ = std::move(configs).value();
  readings_ = std::move(readings).value();
  states_ = std::move(states).value();
  goals_ = std::move(goals).value();
  maps_ = std::move(maps).value();
  patches_ = std::move(patches).value();
  goals_->SetDataCallback(wakeup_.Callback());
  maps_->SetDataCallback(wakeup_.Callback());
  patches_->SetDataCallback(wakeup_.Callback());

  for (const session::SessionSpec& honest : honest_sessions_) {
    BIONIC_RETURN_IF_ERROR(configs_->Write(session::ConfigFromSpec(honest)));
  }
  BIONIC_RETURN_IF_ERROR(configs_->Write(session::ConfigFromSpec(flood_)));
  // Kriging reads the readings; the planner's goals come back on their own topic.
  if (!readings_->WaitForMatched(1, std::chrono::seconds(30)) ||
      !goals_->WaitForMatched(1, std::chrono::seconds(30))) {
    return Status::Unavailable("the services did not come up (logs in " + dir_.string() + ")");
  }
  out << "flood benchmark: kriging and planner as processes; honest session "
      << options_.honest_agents << " agents on " << options_.honest_grid_cells << "x"
      << options_.honest_grid_cells << " cells of 1 m; flood " << options_.flood_readings
      << " readings at up to " << options_.flood_rate_per_s << "/s from " << options_.flood_agents
      << " agents on " << options_.flood_grid_cells << "x" << options_.flood_grid_cells
      << " cells of 4 m\n";

  team_.resize(static_cast<size_t>(options_.honest_agents));
  for (size_t a = 0; a < team_.size(); ++a) {
    team_[a].id = "honest-" + std::to_string(a + 1);
    team_[a].col = static_cast<int>(random_.Below(options_.honest_grid_cells));
    team_[a].row = static_cast<int>(random_.Below(options_.honest_grid_cells));
  }
  for (int a = 0; a < options_.flood_agents; ++a) {
    flooders_.push_back("flood-" + std::to_string(a + 1));
  }
  return Announce();
}

// Liveliness and positions: the planner plans only for agents it knows to be active.
Status FloodRun::Announce() {
  for (const HonestAgent& a : team_) {
    msg::AgentState state;
    state.session_id(honest_->session_id);
    state.agent_id(a.id);
    state.status(msg::AGENT_ACTIVE);
    state.position().east_m(honest_->grid.CentreX(a.col));
    state.position().north_m(honest_->grid.CentreY(a.row));
    BIONIC_RETURN_IF_ERROR(states_->Write(state));
  }
  for (const std::string& id : flooders_) {
    msg::AgentState state;
    state.session_id(flood_.session_id);
    state.agent_id(id);
    state.status(msg::AGENT_ACTIVE);
    BIONIC_RETURN_IF_ERROR(states_->Write(state));
  }
  return Status::Ok();
}

Status FloodRun::SendHonest(HonestAgent& a) {
  a.sent = Clock::now();
  a.due = false;
  a.waiting = true;
  a.mapped = false;
  return readings_->Write(
      Reading(*honest_, a.id, ++a.seq, honest_->grid.CentreX(a.col), honest_->grid.CentreY(a.row)));
}

Status FloodRun::SendDueHonest(Phase& phase) {
  const auto now = Clock::now();
  for (HonestAgent& a : team_) {
    if (a.due && now >= a.next && phase.walking) BIONIC_RETURN_IF_ERROR(SendHonest(a));
  }
  return Status::Ok();
}

// As many flood readings as the rate allows by now.
Status FloodRun::SendDueFlood(Phase& phase) {
  const double due = options_.flood_rate_per_s * Ms(Clock::now() - phase.started) / 1000.0;
  while (phase.flood_sent < options_.flood_readings && phase.flood_sent < static_cast<int>(due)) {
    const std::string& agent = flooders_[static_cast<size_t>(phase.flood_sent) % flooders_.size()];
    const uint32_t seq = static_cast<uint32_t>(phase.flood_sent / options_.flood_agents + 1);
    const double side = flood_.grid.WidthM();
    BIONIC_RETURN_IF_ERROR(readings_->Write(
        Reading(flood_, agent, seq, random_.Uniform() * side, random_.Uniform() * side)));
    phase.flood_sent_at.push_back(Clock::now());
    ++phase.flood_sent;
  }
  return Status::Ok();
}

void FloodRun::TakeMaps(Phase& phase) {
  for (auto& s : maps_->Take()) {
    if (s.meta.valid_data) NoteMap(s.data, phase);
  }
  // A patch's header is its version's: the planner, holding the version before, has the map
  // when the patch arrives.
  for (auto& s : patches_->Take()) {
    if (s.meta.valid_data) NoteMap(s.data.header(), phase);
  }
}

void FloodRun::NoteMap(const msg::MapEstimate& map, Phase& phase) {
  if (map.session_id() == honest_->session_id) {
    // Kriging's part of the round trip: the first map whose triggers name the reading.
    for (const msg::MapTrigger& t : map.triggers()) {
      for (HonestAgent& a : team_) {
        if (a.id != t.agent_id() || a.mapped || t.agent_seq() != a.seq || !a.waiting) continue;
        a.mapped = true;
        if (a.seq > 1) phase.honest_maps.push_back(Ms(Clock::now() - a.sent));
      }
    }
  }
  if (map.session_id() != flood_.session_id) return;
  const size_t count = std::min<size_t>(map.measurement_count(), phase.flood_sent_at.size());
  for (; phase.flood_mapped < count; ++phase.flood_mapped) {
    flood_latency_.push_back(Ms(Clock::now() - phase.flood_sent_at[phase.flood_mapped]));
  }
}

Status FloodRun::TakeGoals(Phase& phase) {
  for (auto& s : goals_->Take()) {
    if (!s.meta.valid_data || s.data.session_id() != honest_->session_id) continue;
    for (HonestAgent& a : team_) {
      if (a.id != s.data.agent_id() || !a.waiting || s.data.for_agent_seq() != a.seq) continue;
      a.waiting = false;
      // Each agent's first round trip waits for the services to settle after their start.
      if (a.seq > 1) phase.round_trips.push_back(Ms(Clock::now() - a.sent));
      a.col = s.data.waypoint().col();
      a.row = s.data.waypoint().row();
      phase.timed_enough = static_cast<int>(phase.round_trips.size()) >= options_.samples;
      // The walk to the goal, as a person would, before the next reading.
      a.due = true;
      a.next = Clock::now() + std::chrono::milliseconds(options_.honest_pause_ms);
    }
  }
  return Status::Ok();
}

Status FloodRun::RunPhase(bool flooding, std::ostream& out) {
  Phase phase;
  phase.flooding = flooding;
  // A session of its own for each phase, from its first reading, and agents that start again.
  honest_ = &honest_sessions_[flooding ? 1 : 0];
  for (HonestAgent& a : team_) {
    HonestAgent fresh;
    fresh.id = a.id;
    fresh.col = a.col;
    fresh.row = a.row;
    a = fresh;
  }
  BIONIC_RETURN_IF_ERROR(Announce());
  for (HonestAgent& a : team_) BIONIC_RETURN_IF_ERROR(SendHonest(a));
  phase.started = Clock::now();
  // Both phases last as long as the flood is sent for (alone, that long or `alone_s`; beside it,
  // until it is sent), and at least until `samples` round trips are timed; beside the flood, then
  // until every flood reading is mapped.
  const auto flood_time = std::chrono::duration<double>(
      static_cast<double>(options_.flood_readings) / options_.flood_rate_per_s);
  const auto alone_time =
      options_.alone_s > 0.0 ? std::chrono::duration<double>(options_.alone_s) : flood_time;
  // A phase that runs on for half an hour beyond that has stalled (a slow flood's phases are
  // long: 20,000 readings at 10/s are sent for 33 minutes).
  const auto deadline =
      phase.started +
      std::chrono::duration_cast<Clock::duration>(flooding ? flood_time : alone_time) +
      std::chrono::minutes(30);
  const auto sending = [&] {
    return flooding ? phase.flood_sent < options_.flood_readings
                    : Clock::now() - phase.started < alone_time;
  };
  for (;;) {
    phase.walking = !phase.timed_enough || sending();
    const bool flood_due = flooding && phase.flood_mapped < phase.flood_sent_at.size();
    if (!phase.walking && !flood_due) break;
    if (Clock::now() > deadline) return Status::DeadlineExceeded("the loop stalled");
    if (flooding) BIONIC_RETURN_IF_ERROR(SendDueFlood(phase));
    BIONIC_RETURN_IF_ERROR(SendDueHonest(phase));
    wakeup_.Wait(std::chrono::milliseconds(5));
    (void)states_->AssertLiveliness();
    TakeMaps(phase);
    BIONIC_RETURN_IF_ERROR(TakeGoals(phase));
    kriging_peak_ = std::max(kriging_peak_, ResidentMb(kriging_->pid(), "VmRSS"));
    planner_peak_ = std::max(planner_peak_, ResidentMb(planner_->pid(), "VmRSS"));
  }
  Print(phase, out);
  return Status::Ok();
}

void FloodRun::Print(const Phase& phase, std::ostream& out) const {
  char line[240];
  std::snprintf(line, sizeof line,
                "honest round trip %s: p50 %.1f ms, p95 %.1f ms, max %.1f ms (%zu)\n",
                phase.flooding ? "beside the flood" : "alone", Percentile(phase.round_trips, 0.5),
                Percentile(phase.round_trips, 0.95), Percentile(phase.round_trips, 1.0),
                phase.round_trips.size());
  out << line;
  std::snprintf(line, sizeof line, "  of which reading to its map: p50 %.1f ms, p95 %.1f ms\n",
                Percentile(phase.honest_maps, 0.5), Percentile(phase.honest_maps, 0.95));
  out << line;
  if (phase.flooding) {
    std::snprintf(line, sizeof line,
                  "flood reading to its map: p50 %.1f ms, p95 %.1f ms, max %.1f ms (%zu readings "
                  "in %.1f s)\n",
                  Percentile(flood_latency_, 0.5), Percentile(flood_latency_, 0.95),
                  Percentile(flood_latency_, 1.0), flood_latency_.size(),
                  Ms(Clock::now() - phase.started) / 1000.0);
    out << line;
    // The latency in reading order, so that a slow start (few readings, every cell's
    // neighbourhood changing) shows apart from the rest.
    out << "  p50 / p95 by fifths of the readings (ms):";
    const size_t n = flood_latency_.size();
    for (size_t f = 0; f < 5 && n >= 5; ++f) {
      const std::vector<double> part(
          flood_latency_.begin() + static_cast<std::ptrdiff_t>(f * n / 5),
          flood_latency_.begin() + static_cast<std::ptrdiff_t>((f + 1) * n / 5));
      std::snprintf(line, sizeof line, " %.0f / %.0f", Percentile(part, 0.5),
                    Percentile(part, 0.95));
      out << line << (f < 4 ? "," : "");
    }
    out << "\n";
  }
}

void FloodRun::Finish(std::ostream& out) {
  char line[200];
  std::snprintf(line, sizeof line,
                "kriging RSS: peak seen %.0f MB, high-water %.0f MB; planner peak seen %.0f MB\n",
                kriging_peak_, ResidentMb(kriging_->pid(), "VmHWM"), planner_peak_);
  out << line;
  kriging_->Stop();
  planner_->Stop();
  fs::remove_all(dir_);
}

}  // namespace

Status RunFloodBench(const FloodBenchOptions& options, std::ostream& out) {
  if (std::string error; !options.IsValid(&error)) return Status::InvalidArgument(error);
  FloodRun run(options);
  BIONIC_RETURN_IF_ERROR(run.Start(out));
  BIONIC_RETURN_IF_ERROR(run.RunPhase(/*flooding=*/false, out));
  BIONIC_RETURN_IF_ERROR(run.RunPhase(/*flooding=*/true, out));
  run.Finish(out);
  return Status::Ok();
}

}  // namespace bionic::bench
