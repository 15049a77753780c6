#include "bench/flood_bench.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <thread>

#include "bench/bench_session.h"
#include "bench/loopback_participant.h"
#include "core/clock.h"
#include "core/random.h"
#include "core/subprocess.h"
#include "dds/participant.h"
#include "dds/wakeup.h"
#include "session/session_spec.h"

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
  bool waiting = false;
  bool mapped = false;  // a map of the honest session holds its newest reading
};

}  // namespace

Status RunFloodBench(const FloodBenchOptions& options, std::ostream& out) {
  if (std::string error; !options.IsValid(&error)) return Status::InvalidArgument(error);
  const std::string exe = options.executable.empty() ? SelfExecutable() : options.executable;
  const fs::path dir = fs::temp_directory_path() / ("bionic_flood_" + std::to_string(getpid()));
  fs::create_directories(dir);
  const int domain =
      options.domain_id >= 0 ? options.domain_id : 200 + static_cast<int>(getpid() % 30);
  const std::vector<std::string> env = {"BIONIC_DOMAIN_ID=" + std::to_string(domain),
                                        "BIONIC_DDS_LOCALHOST=1", "BIONIC_LOG_LEVEL=warning"};
  Subprocess kriging({exe, "kriging"}, env, (dir / "kriging.log").string());
  Subprocess planner({exe, "planner"}, env, (dir / "planner.log").string());

  auto participant = LoopbackParticipant(domain, "flood-bench");
  if (!participant.ok()) return participant.status();
  auto configs = (*participant)->CreateWriter<msg::SessionConfig>();
  auto readings = (*participant)->CreateWriter<msg::Measurement>();
  auto states = (*participant)->CreateWriter<msg::AgentState>();
  auto goals = (*participant)->CreateReader<msg::GoalAssignment>();
  auto maps = (*participant)->CreateReader<msg::MapEstimate>();
  for (const Status& s :
       {configs.status(), readings.status(), states.status(), goals.status(), maps.status()}) {
    BIONIC_RETURN_IF_ERROR(s);
  }
  dds::Wakeup wakeup;
  (*goals)->SetDataCallback(wakeup.Callback());
  (*maps)->SetDataCallback(wakeup.Callback());

  const session::SessionSpec honest =
      BenchSession("honest", options.honest_grid_cells, 1.0, options.honest_agents);
  const session::SessionSpec flood =
      BenchSession("flood", options.flood_grid_cells, 4.0, options.flood_agents);
  BIONIC_RETURN_IF_ERROR((*configs)->Write(session::ConfigFromSpec(honest)));
  BIONIC_RETURN_IF_ERROR((*configs)->Write(session::ConfigFromSpec(flood)));
  // Kriging reads the readings; the planner's goals come back on their own topic.
  if (!(*readings)->WaitForMatched(1, std::chrono::seconds(30)) ||
      !(*goals)->WaitForMatched(1, std::chrono::seconds(30))) {
    return Status::Unavailable("the services did not come up (logs in " + dir.string() + ")");
  }
  out << "flood benchmark: kriging and planner as processes; honest session "
      << options.honest_agents << " agents on " << options.honest_grid_cells << "x"
      << options.honest_grid_cells << " cells of 1 m; flood " << options.flood_readings
      << " readings at up to " << options.flood_rate_per_s << "/s from " << options.flood_agents
      << " agents on " << options.flood_grid_cells << "x" << options.flood_grid_cells
      << " cells of 4 m\n";

  Random random(options.seed);
  std::vector<HonestAgent> team(static_cast<size_t>(options.honest_agents));
  for (size_t a = 0; a < team.size(); ++a) {
    team[a].id = "honest-" + std::to_string(a + 1);
    team[a].col = static_cast<int>(random.Below(options.honest_grid_cells));
    team[a].row = static_cast<int>(random.Below(options.honest_grid_cells));
  }
  std::vector<std::string> flooders;
  for (int a = 0; a < options.flood_agents; ++a)
    flooders.push_back("flood-" + std::to_string(a + 1));
  const auto announce = [&]() -> Status {
    // Liveliness and positions: the planner plans only for agents it knows to be active.
    for (const HonestAgent& a : team) {
      msg::AgentState state;
      state.session_id(honest.session_id);
      state.agent_id(a.id);
      state.status(msg::AGENT_ACTIVE);
      state.position().east_m(honest.grid.CentreX(a.col));
      state.position().north_m(honest.grid.CentreY(a.row));
      BIONIC_RETURN_IF_ERROR((*states)->Write(state));
    }
    for (const std::string& id : flooders) {
      msg::AgentState state;
      state.session_id(flood.session_id);
      state.agent_id(id);
      state.status(msg::AGENT_ACTIVE);
      BIONIC_RETURN_IF_ERROR((*states)->Write(state));
    }
    return Status::Ok();
  };
  BIONIC_RETURN_IF_ERROR(announce());

  const auto send_honest = [&](HonestAgent& a) -> Status {
    a.sent = Clock::now();
    a.waiting = true;
    a.mapped = false;
    return (*readings)->Write(
        Reading(honest, a.id, ++a.seq, honest.grid.CentreX(a.col), honest.grid.CentreY(a.row)));
  };

  // Phase 1: the honest session alone; phase 2: beside the flood.
  std::vector<double> flood_latency;
  double kriging_peak = 0.0, planner_peak = 0.0;
  for (int phase = 1; phase <= 2; ++phase) {
    const bool flooding = phase == 2;
    std::vector<double> round_trips, honest_maps;
    for (HonestAgent& a : team) BIONIC_RETURN_IF_ERROR(send_honest(a));
    int flood_sent = 0;
    std::vector<Clock::time_point> flood_sent_at;
    size_t flood_mapped = 0;  // readings covered by the newest flood map seen
    const auto started = Clock::now();
    const auto deadline = started + std::chrono::minutes(30);
    bool timed_enough = false;
    while (!timed_enough || (flooding && (flood_sent < options.flood_readings ||
                                          flood_mapped < flood_sent_at.size()))) {
      if (Clock::now() > deadline) return Status::DeadlineExceeded("the loop stalled");
      if (flooding && flood_sent < options.flood_readings) {
        // As many readings as the rate allows by now.
        const double due = options.flood_rate_per_s * Ms(Clock::now() - started) / 1000.0;
        while (flood_sent < options.flood_readings && flood_sent < static_cast<int>(due)) {
          const std::string& agent = flooders[static_cast<size_t>(flood_sent) % flooders.size()];
          const uint32_t seq = static_cast<uint32_t>(flood_sent / options.flood_agents + 1);
          const double side = flood.grid.WidthM();
          BIONIC_RETURN_IF_ERROR((*readings)->Write(
              Reading(flood, agent, seq, random.Uniform() * side, random.Uniform() * side)));
          flood_sent_at.push_back(Clock::now());
          ++flood_sent;
        }
      }
      wakeup.Wait(std::chrono::milliseconds(5));
      (void)(*states)->AssertLiveliness();
      for (auto& s : (*maps)->Take()) {
        if (s.meta.valid_data && s.data.session_id() == honest.session_id) {
          // Kriging's part of the round trip: the first map whose triggers name the reading.
          for (const msg::MapTrigger& t : s.data.triggers()) {
            for (HonestAgent& a : team) {
              if (a.id != t.agent_id() || a.mapped || t.agent_seq() != a.seq || !a.waiting)
                continue;
              a.mapped = true;
              if (static_cast<int>(honest_maps.size()) < options.samples) {
                honest_maps.push_back(Ms(Clock::now() - a.sent));
              }
            }
          }
        }
        if (!s.meta.valid_data || s.data.session_id() != flood.session_id) continue;
        const size_t count = std::min<size_t>(s.data.measurement_count(), flood_sent_at.size());
        for (; flood_mapped < count; ++flood_mapped) {
          flood_latency.push_back(Ms(Clock::now() - flood_sent_at[flood_mapped]));
        }
      }
      for (auto& s : (*goals)->Take()) {
        if (!s.meta.valid_data || s.data.session_id() != honest.session_id) continue;
        for (HonestAgent& a : team) {
          if (a.id != s.data.agent_id() || !a.waiting || s.data.for_agent_seq() != a.seq) continue;
          a.waiting = false;
          if (static_cast<int>(round_trips.size()) < options.samples) {
            round_trips.push_back(Ms(Clock::now() - a.sent));
          }
          a.col = s.data.waypoint().col();
          a.row = s.data.waypoint().row();
          timed_enough = static_cast<int>(round_trips.size()) >= options.samples;
          // Beside the flood the honest agents keep walking until it is over.
          if (!timed_enough || (flooding && flood_sent < options.flood_readings)) {
            BIONIC_RETURN_IF_ERROR(send_honest(a));
          }
        }
      }
      kriging_peak = std::max(kriging_peak, ResidentMb(kriging.pid(), "VmRSS"));
      planner_peak = std::max(planner_peak, ResidentMb(planner.pid(), "VmRSS"));
    }
    char line[240];
    std::snprintf(line, sizeof line,
                  "honest round trip %s: p50 %.1f ms, p95 %.1f ms, max %.1f ms (%zu)\n",
                  flooding ? "beside the flood" : "alone", Percentile(round_trips, 0.5),
                  Percentile(round_trips, 0.95), Percentile(round_trips, 1.0), round_trips.size());
    out << line;
    std::snprintf(line, sizeof line, "  of which reading to its map: p50 %.1f ms, p95 %.1f ms\n",
                  Percentile(honest_maps, 0.5), Percentile(honest_maps, 0.95));
    out << line;
    if (flooding) {
      std::snprintf(line, sizeof line,
                    "flood reading to its map: p50 %.1f ms, p95 %.1f ms, max %.1f ms (%zu readings "
                    "in %.1f s)\n",
                    Percentile(flood_latency, 0.5), Percentile(flood_latency, 0.95),
                    Percentile(flood_latency, 1.0), flood_latency.size(),
                    Ms(Clock::now() - started) / 1000.0);
      out << line;
    }
  }
  char line[200];
  std::snprintf(line, sizeof line,
                "kriging RSS: peak seen %.0f MB, high-water %.0f MB; planner peak seen %.0f MB\n",
                kriging_peak, ResidentMb(kriging.pid(), "VmHWM"), planner_peak);
  out << line;
  kriging.Stop();
  planner.Stop();
  fs::remove_all(dir);
  return Status::Ok();
}

}  // namespace bionic::bench
