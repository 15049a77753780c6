#include "study/goal_weight_sweep.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <sstream>

#include "core/atomic_file.h"
#include "core/random.h"
#include "metrics/hypothesis.h"
#include "study/paper_strategies.h"

namespace bionic::study {
namespace {

// The weight swept for every one of `sizes` team sizes whose mean score over them is lowest
// (agents 0); an infinite score when no weight was swept for all of them.
SweepChoice PooledChoice(const std::map<double, std::pair<double, int>>& pooled, int sizes) {
  SweepChoice one;
  one.best_score = std::numeric_limits<double>::infinity();
  for (const auto& [weight, sum_count] : pooled) {
    if (sum_count.second != sizes) continue;
    const double mean = sum_count.first / sizes;
    if (mean < one.best_score) {
      one.best_score = mean;
      one.best_weight = weight;
    }
  }
  return one;
}

namespace fs = std::filesystem;

constexpr int kSseMetric = 5;
constexpr int kReportedMetrics[] = {5, 2, 4};  // SSE, CA90, CA99

}  // namespace

std::vector<RunSpec> GoalWeightSweepRuns(const std::vector<double>& weights,
                                         const std::vector<int>& agents) {
  std::vector<RunSpec> runs;
  for (int n : agents) {
    for (double w : weights) {
      RunSpec r;
      r.strategy = paper::kSbs;
      r.agents = n;
      search::SbsWeights sbs;
      sbs.prefer_current_goal = w;
      r.weights = sbs;
      runs.push_back(r);
    }
  }
  return runs;
}

StatusOr<std::vector<SweepChoice>> WriteGoalWeightSweep(const StudyResults& results) {
  const auto& milestones = results.config.simulation.milestones_percent;
  // Team size → the configurations of each weight.
  std::map<int, std::vector<const ConfigResults*>> by_agents;
  for (const ConfigResults& c : results.configs) {
    if (c.spec.strategy != paper::kSbs || c.spec.obstacles != "none" || c.maps.empty()) continue;
    by_agents[c.spec.agents].push_back(&c);
  }
  const auto weight_of = [&](const ConfigResults* c) {
    return c->spec.EffectiveWeights(results.config.simulation.goal_weight).prefer_current_goal;
  };
  std::ostringstream csv, md;
  csv.precision(9);
  csv << "agents,prefer_current_goal,maps,milestone_percent,metric,mean,ci95_low,ci95_high\n";
  std::ostringstream scores_csv;
  scores_csv.precision(9);
  md << "| N | weight | maps |";
  for (int p : milestones) md << " SSE T=" << p << "% |";
  for (int p : milestones) md << " CA90 T=" << p << "% |";
  for (int p : milestones) md << " CA99 T=" << p << "% |";
  md << " score |\n|---|---|---|";
  for (size_t k = 0; k < 3 * milestones.size(); ++k) md << "---|";
  md << "---|\n";
  std::vector<SweepChoice> choices;
  std::map<double, std::pair<double, int>> pooled;  // weight → (sum of scores, team sizes)
  uint64_t stream = 0;
  for (auto& [agents, configs] : by_agents) {
    std::sort(configs.begin(), configs.end(), [&](const ConfigResults* a, const ConfigResults* b) {
      return weight_of(a) < weight_of(b);
    });
    std::vector<double> lowest(milestones.size(), std::numeric_limits<double>::infinity());
    for (const ConfigResults* c : configs) {
      for (size_t k = 0; k < milestones.size(); ++k) {
        lowest[k] =
            std::min(lowest[k], metrics::Summarise(c->milestone_values[kSseMetric][k]).mean);
      }
    }
    SweepChoice choice;
    choice.agents = agents;
    choice.best_score = std::numeric_limits<double>::infinity();
    for (const ConfigResults* c : configs) {
      const double weight = weight_of(c);
      md << "| " << agents << " | " << weight << " | " << c->maps.size() << " |";
      double score = 0.0;
      for (int metric : kReportedMetrics) {
        for (size_t k = 0; k < milestones.size(); ++k) {
          const std::vector<double>& v = c->milestone_values[metric][k];
          const double mean = metrics::Summarise(v).mean;
          const metrics::Interval ci = metrics::BootstrapMeanInterval(
              v, 0.95, 2000, Random::Derive(results.config.seed, 0x5EE9 + stream++));
          csv << agents << "," << weight << "," << c->maps.size() << "," << milestones[k] << ","
              << MetricName(metric) << "," << mean << "," << ci.low << "," << ci.high << "\n";
          const int digits = metric == kSseMetric ? 1 : 2;
          md << " " << Fixed(mean, digits) << " [" << Fixed(ci.low, digits) << ", "
             << Fixed(ci.high, digits) << "] |";
          if (metric == kSseMetric && lowest[k] > 0.0) score += mean / lowest[k];
        }
      }
      score /= static_cast<double>(milestones.size());
      md << " " << Fixed(score, 3) << " |\n";
      scores_csv << agents << "," << weight << "," << score << "\n";
      pooled[weight].first += score;
      ++pooled[weight].second;
      if (score < choice.best_score) {
        choice.best_score = score;
        choice.best_weight = weight;
      }
    }
    choices.push_back(choice);
  }
  md << "\nscore: the mean over the milestones of the weight's mean SSE over the lowest mean SSE "
        "of any weight at that milestone (1: best at every milestone). Intervals: bootstrap "
        "95 % of the mean, 2000 resamples of the maps.\n\n| N | best weight | score |\n"
        "|---|---|---|\n";
  for (const SweepChoice& c : choices) {
    md << "| " << c.agents << " | " << c.best_weight << " | " << Fixed(c.best_score, 3) << " |\n";
  }
  md << "\nAs a rule: `--goal-weight " << SweepRuleName(choices) << "`\n";
  // Each size's best is one noisy estimate; where their scores lie close, one weight for every
  // size, chosen on all of them, keeps the noise out of the comparisons between sizes.
  const SweepChoice one = PooledChoice(pooled, static_cast<int>(choices.size()));
  if (one.best_score < std::numeric_limits<double>::infinity()) {
    md << "\nOne weight for every team size (the lowest mean score over the " << choices.size()
       << " sizes): `--goal-weight fixed:" << one.best_weight << "`, mean score "
       << Fixed(one.best_score, 3) << "\n";
  }
  const fs::path out(results.config.out_dir);
  BIONIC_RETURN_IF_ERROR(WriteFileAtomically((out / "goal_weight_sweep.csv").string(), csv.str()));
  BIONIC_RETURN_IF_ERROR(
      WriteFileAtomically((out / "goal_weight_sweep_scores.csv").string(),
                          "agents,prefer_current_goal,score\n" + scores_csv.str()));
  BIONIC_RETURN_IF_ERROR(WriteFileAtomically((out / "goal_weight_sweep.md").string(),
                                             "# Current-goal weight sweep\n\n" + md.str()));
  return choices;
}

std::string SweepRuleName(const std::vector<SweepChoice>& choices) {
  std::ostringstream s;
  s << "table:";
  for (size_t i = 0; i < choices.size(); ++i) {
    s << (i ? "," : "") << choices[i].agents << "=" << choices[i].best_weight;
  }
  return s.str();
}

}  // namespace bionic::study
