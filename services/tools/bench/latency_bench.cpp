#include "bench/latency_bench.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>

#include "bench/loopback_participant.h"
#include "core/clock.h"
#include "core/random.h"
#include "core/subprocess.h"
#include "dds/participant.h"
#include "dds/wakeup.h"
#include "launcher/supervisor.h"
#include "metrics/map_metrics.h"
#include "session/session_spec.h"
#include "session/square_session.h"

namespace bionic::bench {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

double ResidentMb(pid_t pid) {
  std::ifstream status("/proc/" + std::to_string(pid) + "/status");
  for (std::string line; std::getline(status, line);) {
    if (line.rfind("VmRSS:", 0) == 0) return std::atof(line.c_str() + 6) / 1024.0;
  }
  return 0.0;
}

struct Agent {
  std::string id;
  search::Cell cell;
  uint32_t seq = 0;
  Clock::time_point sent;
  bool waiting = false;
};

// Agent a's next reading where it stands (up to `jitter_m` / 2 from its cell's centre): the
// value of a smooth surface there.
msg::Measurement NextReading(const session::SessionSpec& spec, double jitter_m, Agent* a,
                             Random* random) {
  msg::Measurement m;
  m.session_id(spec.session_id);
  m.agent_id(a->id);
  m.agent_seq(++a->seq);
  m.measurement_id(a->id + "-" + std::to_string(a->seq));
  m.taken_unix_ms(NowUnixMs());
  m.published_unix_ms(NowUnixMs());
  m.position().east_m(spec.grid.CentreX(a->cell.col) + jitter_m * (random->Uniform() - 0.5));
  m.position().north_m(spec.grid.CentreY(a->cell.row) + jitter_m * (random->Uniform() - 0.5));
  m.position().col(a->cell.col);
  m.position().row(a->cell.row);
  m.value(0.5 + 0.3 * std::sin(a->cell.col / 13.0) * std::cos(a->cell.row / 9.0));
  m.vwc_m3m3(std::nan(""));
  m.temperature_c(std::nan(""));
  m.ec_us_cm(std::nan(""));
  m.source("bench");
  return m;
}

}  // namespace

Status RunLatencyBench(const LatencyBenchOptions& options, std::ostream& out) {
  if (std::string error; !options.IsValid(&error)) return Status::InvalidArgument(error);
  const std::string exe = options.executable.empty() ? SelfExecutable() : options.executable;
  const fs::path dir = fs::temp_directory_path() / ("bionic_latency_" + std::to_string(getpid()));
  fs::create_directories(dir);
  out << "reading-to-next-goal latency: recorder, kriging and planner as processes, "
      << options.grid_cells << "×" << options.grid_cells << " grid of 1 m cells, readings "
      << (options.off_centre ? "anywhere in their cells" : "at cell centres") << ", "
      << options.samples << " round trips per point\n"
      << "agents  readings      p50       p95       max   kriging RSS  planner RSS  recorder RSS\n";
  for (int agents : options.agents) {
    const int domain = options.domain_id >= 0 ? options.domain_id
                                              : 200 + static_cast<int>((getpid() + agents) % 30);
    const std::vector<std::string> env = {"BIONIC_DOMAIN_ID=" + std::to_string(domain),
                                          "BIONIC_DDS_LOCALHOST=1", "BIONIC_LOG_LEVEL=warning"};
    const std::string store = (dir / ("store_" + std::to_string(agents) + ".sqlite")).string();
    fs::remove(store);
    Subprocess recorder({exe, "recorder", "--store", store}, env, (dir / "recorder.log").string());
    Subprocess kriging({exe, "kriging"}, env, (dir / "kriging.log").string());
    Subprocess planner({exe, "planner"}, env, (dir / "planner.log").string());

    auto participant = LoopbackParticipant(domain, "latency-bench");
    if (!participant.ok()) return participant.status();
    auto configs = (*participant)->CreateWriter<msg::SessionConfig>();
    auto readings = (*participant)->CreateWriter<msg::Measurement>();
    auto states = (*participant)->CreateWriter<msg::AgentState>();
    auto goals = (*participant)->CreateReader<msg::GoalAssignment>();
    for (const Status& s : {configs.status(), readings.status(), states.status(), goals.status()}) {
      BIONIC_RETURN_IF_ERROR(s);
    }
    dds::Wakeup wakeup;
    (*goals)->SetDataCallback(wakeup.Callback());

    const session::SessionSpec spec = session::SquareSession("latency-" + std::to_string(agents),
                                                             options.grid_cells, 1.0, agents);
    BIONIC_RETURN_IF_ERROR((*configs)->Write(session::ConfigFromSpec(spec)));
    if (!(*readings)->WaitForMatched(2, std::chrono::seconds(30))) {
      return Status::Unavailable("the services did not come up (logs in " + dir.string() + ")");
    }

    // Agents spread over the field, each reading the value of a smooth surface where it stands.
    Random random(options.seed);
    std::vector<Agent> team(static_cast<size_t>(agents));
    for (int a = 0; a < agents; ++a) {
      team[a].id = "bench-" + std::to_string(a + 1);
      team[a].cell = {static_cast<int>(random.Below(options.grid_cells)),
                      static_cast<int>(random.Below(options.grid_cells))};
      msg::AgentState state;
      state.session_id(spec.session_id);
      state.agent_id(team[a].id);
      state.status(msg::AGENT_ACTIVE);
      state.position().east_m(spec.grid.CentreX(team[a].cell.col));
      state.position().north_m(spec.grid.CentreY(team[a].cell.row));
      BIONIC_RETURN_IF_ERROR((*states)->Write(state));
    }
    auto send = [&](Agent& a) -> Status {
      const msg::Measurement m = NextReading(spec, options.off_centre ? 0.8 : 0.0, &a, &random);
      a.sent = Clock::now();
      a.waiting = true;
      return (*readings)->Write(m);
    };
    for (Agent& a : team) BIONIC_RETURN_IF_ERROR(send(a));

    size_t total = static_cast<size_t>(agents);
    std::vector<double> latencies;
    size_t point = 0;
    const auto deadline = Clock::now() + std::chrono::minutes(10);
    while (point < options.at_readings.size()) {
      if (Clock::now() > deadline) return Status::DeadlineExceeded("the loop stalled");
      wakeup.Wait(std::chrono::milliseconds(200));
      // These agents are alive as long as this process is (AgentState liveliness); a lapse
      // would show as agents leaving and the run stalling, which the deadline reports.
      (void)(*states)->AssertLiveliness();
      for (auto& s : (*goals)->Take()) {
        if (!s.meta.valid_data || s.data.session_id() != spec.session_id) continue;
        for (Agent& a : team) {
          if (a.id != s.data.agent_id() || !a.waiting || s.data.for_agent_seq() != a.seq) continue;
          const double ms =
              std::chrono::duration<double, std::milli>(Clock::now() - a.sent).count();
          const int target = options.at_readings[point];
          // Timed: the round trips that end within `samples` readings after the target size.
          if (static_cast<int>(total) >= target) latencies.push_back(ms);
          a.waiting = false;
          a.cell = {s.data.waypoint().col(), s.data.waypoint().row()};
          if (static_cast<int>(latencies.size()) >= options.samples) {
            std::sort(latencies.begin(), latencies.end());
            const auto pct = [&](double p) {
              return latencies[static_cast<size_t>(p * (latencies.size() - 1))];
            };
            char line[200];
            std::snprintf(line, sizeof line,
                          "%6d  %8d  %7.1f ms %7.1f ms %7.1f ms  %8.0f MB  %9.0f MB  %10.0f MB\n",
                          agents, target, pct(0.5), pct(0.95), latencies.back(),
                          ResidentMb(kriging.pid()), ResidentMb(planner.pid()),
                          ResidentMb(recorder.pid()));
            out << line << std::flush;
            latencies.clear();
            ++point;
          }
          if (point < options.at_readings.size()) {
            BIONIC_RETURN_IF_ERROR(send(a));
            ++total;
          }
        }
      }
    }
    kriging.Stop();
    planner.Stop();
    recorder.Stop();
  }
  fs::remove_all(dir);
  return Status::Ok();
}

}  // namespace bionic::bench
