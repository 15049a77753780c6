// The tables of the study's report (study_report.h), each as CSV and Markdown: Table 1's means
// with how often agents got in each other's way, its bootstrap intervals, the aggregate SSE
// test's rows, and every test of Tables 2 and 3 in both directions.
#pragma once

#include <string>

#include "study/study_report.h"

namespace bionic::study {

// "SBS N=4 blocks": how the report names a configuration.
std::string ConfigurationLabel(const RunSpec& spec);

struct Table {
  std::string csv, md;
};

// Table 1: mean (sd) of each metric at each milestone, then how often agents got in each
// other's way.
Table MeanTable(const StudyResults& results);
// Table 1 with bootstrap 95 % intervals of the means (seeded by the study's seed).
Table IntervalTable(const StudyResults& results);
// The rows of the aggregate SSE test table (SBS against PtP over all agent counts).
std::string AggregateRows(const StudyResults& results);

struct TestsBothWays {
  std::string csv, reversed_md, rejections_md;
};

// Every test of Tables 2 and 3 in both directions with each kind of test, and how many each
// rejects.
TestsBothWays EveryTestBothWays(const StudyResults& results);

}  // namespace bionic::study
