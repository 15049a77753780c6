// A spatial coverage design, the way a soil survey without a swarm lays out its samples (Brus,
// de Gruijter & van Groenigen 2006; Walvoort, Brus & de Gruijter 2010, the R package spcosa):
// the free cells are divided into compact strata by k-means on their coordinates and a sample
// point is placed at each stratum's centroid (the stratum's free cell nearest to it). The points
// are split among the agents by the team's partition, each agent walks a short tour through its
// own (nearest neighbour, then 2-opt) and measures every step on the way; budget left after the
// tour goes to the largest gaps in what the team has walked. It ignores the map.
//
// Options (PlannerOptions::strategy_options, all optional):
//   "points"         sample points in all; 0 (default) sizes the design by the budget: as many
//                    points as the agents' tours can visit within steps_per_agent
//   "spacing_cells"  with no budget known, points at about this spacing (default 5 cells)
//   "iterations"     k-means iterations at most (default 30)
//   "seed"           the k-means start (default 1)
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <string>

#include <nlohmann/json.hpp>

#include "search/planning_tools.h"
#include "search/strategies/coverage_design.h"
#include "search/strategy.h"

namespace bionic::search {
namespace {

struct CoverageOptions {
  int points = 0;
  double spacing_cells = 5.0;
  CoverageDesignOptions design;
};

// A cap that keeps a design on a large live grid to about a second of work (coverage_design.h
// subsamples the cells k-means runs on).
constexpr int kMaxPoints = 1000;

StatusOr<CoverageOptions> ParseOptions(const nlohmann::json& json) {
  CoverageOptions o;
  for (const auto& [key, value] : json.items()) {
    if (key != "points" && key != "spacing_cells" && key != "iterations" && key != "seed") {
      return Status::InvalidArgument("unknown coverage option '" + key +
                                     "' (points, spacing_cells, iterations, seed)");
    }
    if (!value.is_number()) {
      return Status::InvalidArgument("coverage option " + key + " must be a number");
    }
  }
  o.points = json.value("points", o.points);
  o.spacing_cells = json.value("spacing_cells", o.spacing_cells);
  o.design.iterations = json.value("iterations", o.design.iterations);
  o.design.seed = json.value("seed", o.design.seed);
  if (o.points < 0 || o.points > kMaxPoints) {
    return Status::InvalidArgument("coverage points must be in [0, " + std::to_string(kMaxPoints) +
                                   "]");
  }
  if (!(o.spacing_cells >= 1.0 && o.spacing_cells <= 1000.0)) {
    return Status::InvalidArgument("coverage spacing_cells must be in [1, 1000]");
  }
  if (o.design.iterations < 1 || o.design.iterations > 1000) {
    return Status::InvalidArgument("coverage iterations must be in [1, 1000]");
  }
  return o;
}

class Coverage : public Strategy {
 public:
  explicit Coverage(const PlannerOptions& planner, const CoverageOptions& options)
      : options_(options), budget_(planner.steps_per_agent) {}

  AgentPlan Plan(PlanningTools& tools, AgentMemory* memory) override {
    const Team& team = tools.team();
    std::vector<std::string> ids;
    for (const TeamMember& m : team) ids.push_back(m.seed.id);
    if (ids != team_ids_) Lay(tools, ids);
    Walk& walk = walks_[team[tools.self()].seed.id];
    for (const TeamMember& m : team) stood_[tools.Index(m.seed.cell)] = 1;
    // A tour point reached is measured (every step is); one that cannot be walked to is left.
    for (; walk.next < walk.tour.size(); ++walk.next) {
      const Cell point = walk.tour[walk.next];
      if (point == tools.here()) {
        visited_[tools.Index(point)] = 1;
        continue;
      }
      const PathResult route = tools.WalkingRoute(point);
      if (!route.found) continue;
      memory->goal = point;
      return tools.StepAlong(point, route.path);
    }
    // The tour is done and budget is left: fill the largest gap, the cell of the agent's region
    // farthest from every cell the team has stood on, kept until reached.
    const fields::ObstacleMask& obstacles = tools.obstacles();
    if (!tools.CanKeep(memory->goal) || stood_[tools.Index(*memory->goal)]) {
      GapDistances(obstacles);
      memory->goal = tools.BestCell(gap_, {}).value_or(tools.here());
    }
    return tools.StepAlong(*memory->goal, tools.WalkingRoute(*memory->goal).path);
  }

 private:
  struct Walk {
    std::vector<Cell> tour;
    size_t next = 0;
  };

  // Points in all: as given, else as many as tours can visit within the budget (a tour through
  // m points of a region of a cells at the design's spacing is about √(a m) steps, so each of
  // the N agents visits B² / a of them), else one per spacing² cells; then fewer while the
  // longest tour exceeds the budget.
  int PointCount(size_t free_cells, size_t agents) const {
    if (options_.points > 0) return options_.points;
    double n;
    if (budget_ > 0) {
      const double region = static_cast<double>(free_cells) / static_cast<double>(agents);
      n = static_cast<double>(agents) * static_cast<double>(budget_) * budget_ / region;
    } else {
      n = static_cast<double>(free_cells) / (options_.spacing_cells * options_.spacing_cells);
    }
    // At least one point per agent, at most a quarter of the free cells (and kMaxPoints); a
    // team larger than that gets the quarter.
    const double most = std::max(1.0, std::min<double>(kMaxPoints, free_cells / 4.0));
    const double least = std::min(static_cast<double>(agents), most);
    return static_cast<int>(std::clamp(std::floor(n), least, most));
  }

  // The design over the free cells, once; its points not yet visited go to the agents by the
  // team's partition, and each agent's to a short tour from where it stands. Done again when
  // the team changes (someone joins or leaves a live session).
  void Lay(PlanningTools& tools, const std::vector<std::string>& ids) {
    const fields::ObstacleMask& obstacles = tools.obstacles();
    const size_t agents = ids.size();
    if (design_.empty()) {
      const size_t free_cells = obstacles.blocked.size() - obstacles.BlockedCount();
      int count = PointCount(free_cells, agents);
      visited_.assign(obstacles.blocked.size(), 0);
      stood_.assign(obstacles.blocked.size(), 0);
      for (int attempt = 0; attempt < 6; ++attempt) {
        design_ = CoverageDesign(obstacles, count, options_.design);
        Split(tools, ids);
        if (options_.points > 0 || budget_ <= 0 || LongestTour(tools) <= budget_) break;
        count = std::max(static_cast<int>(agents), count * 4 / 5);
      }
    } else {
      Split(tools, ids);
    }
    team_ids_ = ids;
  }

  void Split(PlanningTools& tools, const std::vector<std::string>& ids) {
    const std::vector<int>& owner = tools.Regions();
    std::vector<std::vector<Cell>> points(ids.size());
    for (const Cell& p : design_) {
      const size_t g = tools.Index(p);
      if (visited_[g]) continue;
      points[owner.empty() ? 0 : static_cast<size_t>(std::max(owner[g], 0))].push_back(p);
    }
    walks_.clear();
    for (size_t a = 0; a < ids.size(); ++a) {
      walks_[ids[a]].tour = ShortTour(tools.team()[a].seed.cell, points[a]);
    }
  }

  // Chebyshev cells from every free cell to the nearest cell the team stood on (a breadth-first
  // sweep over the free cells), into gap_; blocked cells get −∞.
  void GapDistances(const fields::ObstacleMask& obstacles) {
    const double never = -std::numeric_limits<double>::infinity();
    gap_.assign(obstacles.blocked.size(), never);
    std::vector<size_t> frontier, next;
    for (size_t g = 0; g < stood_.size(); ++g) {
      if (stood_[g] && !obstacles.blocked[g]) {
        gap_[g] = 0.0;
        frontier.push_back(g);
      }
    }
    for (double d = 1.0; !frontier.empty(); d += 1.0, frontier.swap(next)) {
      next.clear();
      for (size_t g : frontier) {
        const int col = static_cast<int>(g % obstacles.width),
                  row = static_cast<int>(g / obstacles.width);
        for (int dr = -1; dr <= 1; ++dr) {
          for (int dc = -1; dc <= 1; ++dc) {
            if (!obstacles.Free(col + dc, row + dr)) continue;
            const size_t n = static_cast<size_t>(row + dr) * obstacles.width + (col + dc);
            if (gap_[n] != never) continue;
            gap_[n] = d;
            next.push_back(n);
          }
        }
      }
    }
    // Free cells no sweep reached (walled off from every stood cell) stay out of the choice.
  }

  int LongestTour(const PlanningTools& tools) const {
    int longest = 0;
    const Team& team = tools.team();
    for (size_t a = 0; a < team.size(); ++a) {
      const auto it = walks_.find(team[a].seed.id);
      if (it != walks_.end())
        longest = std::max(longest, TourSteps(team[a].seed.cell, it->second.tour));
    }
    return longest;
  }

  CoverageOptions options_;
  int budget_;
  std::vector<Cell> design_;
  std::vector<uint8_t> visited_;  // design points measured, by grid index
  std::vector<uint8_t> stood_;    // cells any agent of the team has stood on
  std::vector<double> gap_;       // reused: distance to the nearest stood cell
  std::vector<std::string> team_ids_;
  std::map<std::string, Walk> walks_;
};

StatusOr<std::unique_ptr<Strategy>> MakeCoverage(const PlannerOptions& options) {
  StatusOr<CoverageOptions> parsed = ParseOptions(options.strategy_options);
  if (!parsed.ok()) return parsed.status();
  return std::unique_ptr<Strategy>(new Coverage(options, *parsed));
}

}  // namespace

extern const StrategyInfo kCoverageStrategy;
const StrategyInfo kCoverageStrategy = {
    .name = "coverage",
    .label = "Coverage",
    .summary = "a spatial coverage survey: k-means strata, a short tour through their centres",
    .make = MakeCoverage,
};

}  // namespace bionic::search
