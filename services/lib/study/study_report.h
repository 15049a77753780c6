// What a study's results mean: per-step curves, the paper's Tables 1–3, plots and a report.
//
// Everything is computed from the run files in OUT/runs, so a report can be remade from a
// finished (or partly finished) study without rerunning it.
#pragma once

#include <string>
#include <vector>

#include "metrics/map_metrics.h"
#include "study/study_config.h"

namespace bionic::study {

// The six metrics of the tables, in order: CA50, CA75, CA90, CA95, CA99, SSE.
inline constexpr int kMetricCount = 6;
const char* MetricName(int metric);
double MetricValue(const metrics::MapScore& score, int metric);
inline bool HigherIsBetter(int metric) { return metric < 5; }
// `v` with `digits` decimals ("%.*f"), as the tables and reports print figures.
std::string Fixed(double v, int digits);

// One configuration's runs over the maps found on disk.
struct ConfigResults {
  RunSpec spec;
  // One of several weight combinations of the same strategy, agent count and obstacles (a
  // factorial or a sweep): ranked, and left out of the paper's tables, which pair
  // configurations by strategy and agent count. A study whose every configuration has the same
  // weights (--weights) is a study like any other.
  bool weight_variant = false;
  std::vector<int> maps;                       // map indices present
  std::vector<std::vector<StepMetrics>> runs;  // per map, per step
  // values[m][k]: metric m at milestone k (StudyConfig milestones), one value per map.
  std::vector<std::vector<std::vector<double>>> milestone_values;
};

struct StudyResults {
  StudyConfig config;
  std::vector<ConfigResults> configs;
};

StatusOr<StudyResults> LoadResults(const StudyConfig& config);
// Runs of the study that have no (complete) result in `results`.
size_t MissingRunCount(const StudyResults& results);

// The share of each map's variance in its planar trend (fields::PlanarTrendShare), per map
// index: read from OUT/fields/map_NNN.json as the runner wrote it, or computed from the map.
StatusOr<std::vector<double>> TrendShares(const StudyConfig& config);

// The parameter-selection factorial: every weighted configuration ranked by its overall score,
// the mean over milestones of the mean CA50…CA99 (higher is better), into OUT/factorial.csv.
// Returns the ranking's first rows as Markdown.
StatusOr<std::string> WriteFactorialRanking(const StudyResults& results, size_t top);

// Writes curves/*.csv, table1.csv/.md, table2.csv, table3.csv, plots/*.svg and report.md
// into OUT. `wall_seconds` (when > 0) is reported as the study's time.
Status WriteReport(const StudyResults& results, double wall_seconds);

}  // namespace bionic::study
