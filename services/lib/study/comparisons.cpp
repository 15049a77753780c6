#include "study/comparisons.h"

#include <cassert>
#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>
#include <tuple>

#include "core/options_check.h"
#include "metrics/hypothesis.h"
#include "search/strategy.h"
#include "study/paper_strategies.h"

namespace bionic::study {
namespace {

// The agent counts the tables compare at (those a study ran).
constexpr int kAgentCounts[] = {1, 2, 4, 8, 16, 32};

const ConfigResults* Find(const StudyResults& results, const std::string& strategy, int agents,
                          const std::string& obstacles) {
  for (const ConfigResults& c : results.configs) {
    if (c.spec.strategy == strategy && c.spec.agents == agents && c.spec.obstacles == obstacles &&
        !c.weight_variant && !c.maps.empty()) {
      return &c;
    }
  }
  return nullptr;
}

void ApplyBenjaminiHochberg(std::vector<TestRow>* rows, double alpha) {
  std::vector<double> p;
  for (const TestRow& r : *rows) p.push_back(r.p_value);
  const std::vector<bool> rejected = metrics::BenjaminiHochberg(p, alpha);
  for (size_t i = 0; i < rows->size(); ++i) (*rows)[i].rejected = rejected[i];
}

// The values of metric m at milestone k on the maps both configurations ran.
void Aligned(const ConfigResults& a, const ConfigResults& b, int m, size_t k,
             std::vector<double>* va, std::vector<double>* vb) {
  va->clear();
  vb->clear();
  size_t j = 0;
  for (size_t i = 0; i < a.maps.size(); ++i) {
    while (j < b.maps.size() && b.maps[j] < a.maps[i]) ++j;
    if (j < b.maps.size() && b.maps[j] == a.maps[i]) {
      va->push_back(a.milestone_values[m][k][i]);
      vb->push_back(b.milestone_values[m][k][j]);
    }
  }
}

double PValueFor(const ConfigResults& a, const ConfigResults& b, int m, size_t k, double margin,
                 TestKind kind) {
  if (kind == TestKind::kPaired) {
    std::vector<double> va, vb;
    Aligned(a, b, m, k, &va, &vb);
    return metrics::PairedMarginTestPValue(va, vb, margin, HigherIsBetter(m));
  }
  return metrics::MarginTestPValue(
      metrics::Summarise(a.milestone_values[m][k]), metrics::Summarise(b.milestone_values[m][k]),
      margin, HigherIsBetter(m),
      kind == TestKind::kStudent ? metrics::TTest::kStudent : metrics::TTest::kWelch);
}

std::vector<TestRow> CompareConfigs(
    const StudyResults& results,
    const std::vector<std::tuple<std::string, const ConfigResults*, const ConfigResults*>>& pairs,
    double margin, double alpha, TestOptions options = {}) {
  assert(options.IsValid(nullptr));
  std::vector<TestRow> rows;
  for (const auto& [label, a, b] : pairs) {
    for (size_t k = 0; k < results.config.simulation.milestones_percent.size(); ++k) {
      for (int m = 0; m < kMetricCount; ++m) {
        const metrics::SampleSummary sa = metrics::Summarise(a->milestone_values[m][k]);
        const metrics::SampleSummary sb = metrics::Summarise(b->milestone_values[m][k]);
        TestRow row;
        row.label = label;
        row.milestone = results.config.simulation.milestones_percent[k];
        row.metric = m;
        row.p_value = options.reverse ? PValueFor(*b, *a, m, k, margin, options.kind)
                                      : PValueFor(*a, *b, m, k, margin, options.kind);
        row.rejected = false;
        row.mean_a = sa.mean;
        row.mean_b = sb.mean;
        rows.push_back(row);
      }
    }
  }
  ApplyBenjaminiHochberg(&rows, alpha);
  return rows;
}

}  // namespace

std::string FormatPValue(double p) {
  char buffer[32];
  if (p < 1e-3) {
    std::snprintf(buffer, sizeof buffer, "%.1e", p);
  } else {
    std::snprintf(buffer, sizeof buffer, "%.3f", p);
  }
  return buffer;
}

std::string TestTableMarkdown(const StudyResults& results, const std::vector<TestRow>& rows) {
  std::ostringstream md;
  md << "| | milestone |";
  for (int m = 0; m < kMetricCount; ++m) md << " " << MetricName(m) << " |";
  md << "\n|---|---|";
  for (int m = 0; m < kMetricCount; ++m) md << "---|";
  md << "\n";
  std::map<std::pair<std::string, int>, std::vector<const TestRow*>> grouped;
  std::vector<std::pair<std::string, int>> order;
  for (const TestRow& r : rows) {
    const auto key = std::make_pair(r.label, r.milestone);
    if (!grouped.count(key)) order.push_back(key);
    grouped[key].push_back(&r);
  }
  for (const auto& key : order) {
    md << "| " << key.first << " | T=" << key.second << "% |";
    for (const TestRow* r : grouped[key]) {
      md << " " << FormatPValue(r->p_value) << (r->rejected ? " **✓**" : "") << " |";
    }
    md << "\n";
  }
  (void)results;
  return md.str();
}

std::string TestTableCsv(const std::vector<TestRow>& rows) {
  std::ostringstream csv;
  csv << "comparison,milestone_percent,metric,mean_a,mean_b,p_value,rejected_bh\n";
  for (const TestRow& r : rows) {
    csv << r.label << "," << r.milestone << "," << MetricName(r.metric) << "," << r.mean_a << ","
        << r.mean_b << "," << r.p_value << "," << (r.rejected ? 1 : 0) << "\n";
  }
  return csv.str();
}

std::vector<TestRow> SbsVersusPtp(const StudyResults& results, double margin, double alpha,
                                  TestOptions options) {
  return SbsVersus(results, paper::kPtp, margin, alpha, options);
}

std::vector<TestRow> SbsVersus(const StudyResults& results, const std::string& other, double margin,
                               double alpha, TestOptions options) {
  std::vector<std::tuple<std::string, const ConfigResults*, const ConfigResults*>> pairs;
  for (int n : kAgentCounts) {
    const ConfigResults* sbs = Find(results, paper::kSbs, n, "none");
    const ConfigResults* them = Find(results, other, n, "none");
    if (sbs && them) pairs.emplace_back("N=" + std::to_string(n), sbs, them);
  }
  return CompareConfigs(results, pairs, margin, alpha, options);
}

std::vector<std::string> OtherStrategies(const StudyResults& results) {
  std::vector<std::string> others;
  for (const search::StrategyInfo* info : search::Strategies()) {
    const std::string name = info->name;
    if (name == paper::kSbs || name == paper::kPtp || name == paper::kSpiral) continue;
    for (int n : kAgentCounts) {
      if (Find(results, paper::kSbs, n, "none") && Find(results, name, n, "none")) {
        others.push_back(name);
        break;
      }
    }
  }
  return others;
}

std::vector<TestRow> AgentsVersusHalf(const StudyResults& results, double margin, double alpha,
                                      TestOptions options) {
  std::vector<std::tuple<std::string, const ConfigResults*, const ConfigResults*>> pairs;
  for (int n : {2, 4, 8, 16, 32}) {
    const ConfigResults* more = Find(results, paper::kSbs, n, "none");
    const ConfigResults* half = Find(results, paper::kSbs, n / 2, "none");
    if (more && half) {
      pairs.emplace_back("N=" + std::to_string(n) + " vs " + std::to_string(n / 2), more, half);
    }
  }
  return CompareConfigs(results, pairs, margin, alpha, options);
}

const char* TestKindName(TestKind kind) {
  switch (kind) {
    case TestKind::kWelch:
      return "welch";
    case TestKind::kStudent:
      return "student";
    case TestKind::kPaired:
      return "paired";
  }
  return "welch";
}

std::vector<AggregateRow> AggregateSseTest(const StudyResults& results, double margin,
                                           TestOptions options) {
  std::vector<AggregateRow> rows;
  const auto& milestones = results.config.simulation.milestones_percent;
  for (size_t k = 0; k < milestones.size(); ++k) {
    double mean_s = 0, var_s = 0, mean_p = 0, var_p = 0;
    size_t n_s = 0, n_p = 0, groups = 0;
    std::vector<double> paired_s, paired_p;
    for (int n : {1, 2, 4, 8, 16}) {
      const ConfigResults* sbs = Find(results, paper::kSbs, n, "none");
      const ConfigResults* ptp = Find(results, paper::kPtp, n, "none");
      if (!sbs || !ptp) continue;
      const metrics::SampleSummary a = metrics::Summarise(sbs->milestone_values[5][k]);
      const metrics::SampleSummary b = metrics::Summarise(ptp->milestone_values[5][k]);
      mean_s += a.mean, var_s += a.sd * a.sd, n_s += a.n;
      mean_p += b.mean, var_p += b.sd * b.sd, n_p += b.n;
      std::vector<double> va, vb;
      Aligned(*sbs, *ptp, 5, k, &va, &vb);
      paired_s.insert(paired_s.end(), va.begin(), va.end());
      paired_p.insert(paired_p.end(), vb.begin(), vb.end());
      ++groups;
    }
    if (groups == 0) continue;
    const metrics::SampleSummary a{mean_s / groups, std::sqrt(var_s / groups), n_s};
    const metrics::SampleSummary b{mean_p / groups, std::sqrt(var_p / groups), n_p};
    AggregateRow row;
    row.milestone = milestones[k];
    row.mean_sbs = a.mean;
    row.mean_ptp = b.mean;
    row.n = n_s;
    if (options.kind == TestKind::kPaired) {
      // Every (map, agent count) pair is one paired observation.
      row.p_value = options.reverse
                        ? metrics::PairedMarginTestPValue(paired_p, paired_s, margin, false)
                        : metrics::PairedMarginTestPValue(paired_s, paired_p, margin, false);
    } else {
      const metrics::TTest t =
          options.kind == TestKind::kStudent ? metrics::TTest::kStudent : metrics::TTest::kWelch;
      row.p_value = options.reverse ? metrics::MarginTestPValue(b, a, margin, false, t)
                                    : metrics::MarginTestPValue(a, b, margin, false, t);
    }
    rows.push_back(row);
  }
  return rows;
}

bool TestOptions::IsValid(std::string* error) const {
  return OptionsCheck("TestOptions", error)
      .That(kind == TestKind::kWelch || kind == TestKind::kStudent || kind == TestKind::kPaired,
            "kind", "must be welch, student or paired")
      .ok();
}

}  // namespace bionic::study
