// What each benchmark's options may be: the bounds its run is written for.
#include "bench/flood_bench.h"
#include "bench/gateway_bench.h"
#include "bench/kriging_bench.h"
#include "bench/latency_bench.h"
#include "bench/planner_bench.h"
#include "bench/season_bench.h"
#include "core/options_check.h"

namespace bionic::bench {

bool FloodBenchOptions::IsValid(std::string* error) const {
  return OptionsCheck("FloodBenchOptions", error)
      .Range("honest_agents", honest_agents, 1, 256)
      .Range("honest_grid_cells", honest_grid_cells, 2, 1000)
      .AtLeast("samples", samples, 1)
      .Range("honest_pause_ms", honest_pause_ms, 0, 60000)
      .AtLeast("flood_readings", flood_readings, 0)
      .Range("flood_grid_cells", flood_grid_cells, 2, 1000)
      .Positive("flood_rate_per_s", flood_rate_per_s)
      .Range("flood_agents", flood_agents, 1, 256)
      .Range("alone_s", alone_s, 0.0, 86400.0)
      .Range("map_mb_per_s", map_mb_per_s, -1.0, 1e6)
      .Range("domain_id", domain_id, -1, 232)
      .ok();
}

bool GatewayBenchOptions::IsValid(std::string* error) const {
  return OptionsCheck("GatewayBenchOptions", error)
      .Range("phones", phones, 1, 1000)
      .Range("readings_per_phone", readings_per_phone, 1, 20000)
      .Range("dashboards", dashboards, 0, 32)
      .Range("grid_cells", grid_cells, 2, 500)
      .Positive("cell_size_m", cell_size_m)
      .Positive("timeout_s", timeout_s)
      .Range("domain_id", domain_id, -1, 232)
      .ok();
}

bool KrigingBenchOptions::IsValid(std::string* error) const {
  OptionsCheck check("KrigingBenchOptions", error);
  check.That(grid.width >= 2 && grid.height >= 2 && grid.cell_size_m > 0, "grid",
             "must be at least 2 × 2 cells of a positive size");
  check.That(!sizes.empty(), "sizes", "must name at least one number of readings");
  for (int n : sizes) check.AtLeast("sizes", n, 3);
  // 0 skips the live session; it needs the three readings kriging starts from.
  check.That(session_readings == 0 || session_readings >= 3, "session_readings",
             "must be 0 (no live session) or at least 3");
  return check.AtLeast("repeats", repeats, 1).AtLeast("threads", threads, 0).ok();
}

bool LatencyBenchOptions::IsValid(std::string* error) const {
  OptionsCheck check("LatencyBenchOptions", error);
  check.That(!agents.empty(), "agents", "must name at least one team size");
  for (int n : agents) check.Range("agents", n, 1, 256);
  check.That(!at_readings.empty(), "at_readings", "must name at least one session size");
  for (int n : at_readings) check.AtLeast("at_readings", n, 1);
  return check.AtLeast("samples", samples, 1)
      .Range("grid_cells", grid_cells, 2, 1000)
      .Range("domain_id", domain_id, -1, 232)
      .ok();
}

bool PlannerBenchOptions::IsValid(std::string* error) const {
  OptionsCheck check("PlannerBenchOptions", error);
  check.Range("grid_cells", grid_cells, 2, 1000);
  check.That(!agents.empty(), "agents", "must name at least one team size");
  for (int n : agents) check.Range("agents", n, 1, 256);
  return check.AtLeast("steps", steps, 1).AtLeast("sampled", sampled, 3).ok();
}

bool SeasonBenchOptions::IsValid(std::string* error) const {
  OptionsCheck check("SeasonBenchOptions", error);
  check.That(!ended.empty(), "ended", "must name at least one count of ended sessions");
  for (int n : ended) check.AtLeast("ended", n, 0);
  return check.Range("readings", readings, 1, 20000)
      .Range("repeats", repeats, 1, 1000)
      .NonEmpty("dir", dir)
      .ok();
}

}  // namespace bionic::bench
