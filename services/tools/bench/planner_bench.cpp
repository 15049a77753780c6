#include "bench/planner_bench.h"

#include <algorithm>
#include <chrono>
#include <cstdio>

#include "core/random.h"
#include "fields/fbm.h"
#include "geostat/proxy_maps.h"
#include "search/planner.h"
#include "study/simulation.h"

namespace bionic::bench {
namespace {

double Percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const size_t k = std::min(v.size() - 1, static_cast<size_t>(p * static_cast<double>(v.size())));
  return v[k];
}

}  // namespace

Status RunPlannerBench(const PlannerBenchOptions& options, std::ostream& out) {
  if (std::string error; !options.IsValid(&error)) return Status::InvalidArgument(error);
  const int n = options.grid_cells;
  if (n < 8 || options.steps < 1 || options.sampled < 1) {
    return Status::InvalidArgument("bench planner needs a grid of at least 8 cells and 1 step");
  }
  fields::FbmOptions fbm;
  fbm.width = fbm.height = n;
  StatusOr<fields::Field> field = fields::FractionalBrownianField(fbm, options.seed);
  if (!field.ok()) return field.status();
  const fields::ObstacleMask obstacles = fields::ObstacleMask::None(n, n);
  // The uncertainty of a map kriged from scattered readings: it grows with the distance to the
  // nearest one, which is what makes routes bend.
  Random random(options.seed);
  std::vector<search::Cell> sampled;
  for (int k = 0; k < options.sampled; ++k) {
    sampled.push_back({static_cast<int>(random.Below(static_cast<uint64_t>(n))),
                       static_cast<int>(random.Below(static_cast<uint64_t>(n)))});
  }
  std::vector<double> unused, uncertainty;
  geostat::ProxyMaps(obstacles.width, obstacles.height, sampled, &unused, &uncertainty);
  const search::MapView map{&field->values, &uncertainty};

  char line[256];
  std::snprintf(line, sizeof line, "planner: %d x %d cells, %d steps, %d readings behind the map\n",
                n, n, options.steps, options.sampled);
  out << line;
  out << "strategy      agents   plans   mean ms   p50 ms   p95 ms\n";
  for (const search::StrategyInfo* strategy : search::Strategies()) {
    if (strategy->external) continue;
    for (int agents : options.agents) {
      if (strategy->single_agent && agents > 1) continue;
      if (agents < 1 || agents > n * n / 4) {
        return Status::InvalidArgument("bench planner: agent counts must be in [1, cells / 4]");
      }
      search::PlannerOptions planner_options;
      planner_options.obstacles = obstacles;
      planner_options.strategy = strategy->name;
      planner_options.steps_per_agent = options.steps;
      planner_options.weights = search::SbsWeights::PaperDefaults(agents);
      auto planner = search::Planner::Create(planner_options);
      if (!planner.ok()) return planner.status();
      // As the study plans: each agent sees the others' positions, goals and routes.
      search::Team team = search::TeamAt(search::CentreCells(obstacles, agents));
      std::vector<search::AgentMemory> memory(static_cast<size_t>(agents));
      std::vector<double> ms;
      for (int step = 0; step < options.steps; ++step) {
        for (int a = 0; a < agents; ++a) {
          const auto start = std::chrono::steady_clock::now();
          auto plan = (*planner)->Plan(static_cast<size_t>(a), team, map, &memory[a]);
          ms.push_back(
              std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
                  .count());
          if (!plan.ok()) return plan.status();
          team[a].Follow(*plan);
        }
      }
      double sum = 0.0;
      for (double v : ms) sum += v;
      std::snprintf(line, sizeof line, "%-12s  %6d  %6zu  %8.3f  %7.3f  %7.3f\n", strategy->name,
                    agents, ms.size(), sum / static_cast<double>(ms.size()), Percentile(ms, 0.5),
                    Percentile(ms, 0.95));
      out << line;
    }
  }
  return Status::Ok();
}

}  // namespace bionic::bench
