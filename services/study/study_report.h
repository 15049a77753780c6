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

// One configuration's runs over the maps found on disk.
struct ConfigResults {
  RunSpec spec;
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

struct TestRow {
  std::string label;  // e.g. "N=4"
  int milestone;      // percent
  int metric;
  double p_value;
  bool rejected;  // after Benjamini–Hochberg
  double mean_a, mean_b;
};

// Which test a table uses and in which direction.
enum class TestKind {
  kWelch,    // two-sample, unequal variances
  kStudent,  // two-sample, pooled variance (what the paper most likely used)
  kPaired,   // one-sample on the per-map differences (every configuration runs on the same maps)
};
const char* TestKindName(TestKind kind);
struct TestOptions {
  TestKind kind = TestKind::kWelch;
  // false: the paper's H1 (SBS beats PtP; N beats N/2). true: the reverse (PtP beats SBS; N/2
  // beats N), which the paper also checked.
  bool reverse = false;
};

// Table 2: "SBS beats PtP by at least `margin`", per agent count, milestone and metric.
std::vector<TestRow> SbsVersusPtp(const StudyResults& results, double margin, double alpha,
                                  TestOptions options = {});
// Table 3: "SBS at N agents beats SBS at N/2 by at least `margin`".
std::vector<TestRow> AgentsVersusHalf(const StudyResults& results, double margin, double alpha,
                                      TestOptions options = {});

// The paper's aggregate SSE test, SBS against PtP over the agent counts 1–16 pooled as "the
// mean of means and mean of variances" (n = maps × agent counts per side), at each milestone.
struct AggregateRow {
  int milestone = 0;
  double mean_sbs = 0.0, mean_ptp = 0.0;
  size_t n = 0;  // per side
  double p_value = 1.0;
};
std::vector<AggregateRow> AggregateSseTest(const StudyResults& results, double margin,
                                           TestOptions options = {});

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
