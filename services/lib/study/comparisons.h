// The paper's hypothesis tables from a study's results: Table 2 (SBS against PtP), Table 3
// (N agents against N/2) and the aggregate SSE test, each a one-sided margin test per
// milestone and metric, with Benjamini–Hochberg over a table's rows.
#pragma once

#include <string>
#include <vector>

#include "study/study_report.h"

namespace bionic::study {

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

  // Whether the options can be used; otherwise false, with "TestOptions.<field> …" in *error.
  bool IsValid(std::string* error) const;
};

// Table 2: "SBS beats PtP by at least `margin`", per agent count, milestone and metric.
std::vector<TestRow> SbsVersusPtp(const StudyResults& results, double margin, double alpha,
                                  TestOptions options = {});
// The same test of SBS against any other strategy of the study (by its registered name), on the
// open field at every agent count both ran; reverse: the other beats SBS.
std::vector<TestRow> SbsVersus(const StudyResults& results, const std::string& other, double margin,
                               double alpha, TestOptions options = {});
// The strategies of the study, other than SBS, PtP and the spiral, that ran on the open field at
// an agent count SBS also ran at: the ones SbsVersus can compare, in the registry's order.
std::vector<std::string> OtherStrategies(const StudyResults& results);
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

// A table's rows as Markdown (p-values, ✓ where rejected) and as CSV (means too).
std::string TestTableMarkdown(const StudyResults& results, const std::vector<TestRow>& rows);
std::string TestTableCsv(const std::vector<TestRow>& rows);
// A p-value as the tables print it: three decimals, or a power of ten below 0.001.
std::string FormatPValue(double p);

}  // namespace bionic::study
