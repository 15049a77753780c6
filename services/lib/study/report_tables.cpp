#include "study/report_tables.h"

#include <map>
#include <sstream>

#include "core/random.h"
#include "metrics/hypothesis.h"
#include "search/strategy.h"
#include "study/comparisons.h"

namespace bionic::study {

std::string ConfigurationLabel(const RunSpec& spec) {
  const search::StrategyInfo* info = search::FindStrategy(spec.strategy);
  std::string label = info != nullptr ? info->label : spec.strategy;
  label += " N=" + std::to_string(spec.agents);
  if (spec.obstacles != "none") label += " " + spec.obstacles;
  return label;
}

Table MeanTable(const StudyResults& results) {
  const auto& milestones = results.config.simulation.milestones_percent;
  std::ostringstream t1csv, t1md;
  t1csv << "configuration,maps,milestone_percent,metric,mean,sd\n";
  t1md << "| configuration | T |";
  for (int m = 0; m < kMetricCount; ++m) t1md << " " << MetricName(m) << " |";
  t1md << "\n|---|---|";
  for (int m = 0; m < kMetricCount; ++m) t1md << "---|";
  t1md << "\n";
  for (const ConfigResults& c : results.configs) {
    if (c.runs.empty() || c.weight_variant) continue;
    for (size_t k = 0; k < milestones.size(); ++k) {
      t1md << "| " << ConfigurationLabel(c.spec) << " | " << milestones[k] << "% |";
      for (int m = 0; m < kMetricCount; ++m) {
        const metrics::SampleSummary s = metrics::Summarise(c.milestone_values[m][k]);
        t1csv << c.spec.Key() << "," << c.maps.size() << "," << milestones[k] << ","
              << MetricName(m) << "," << s.mean << "," << s.sd << "\n";
        const int digits = m < 5 ? 2 : 1;
        t1md << " " << Fixed(s.mean, digits) << " (" << Fixed(s.sd, digits) << ") |";
      }
      t1md << "\n";
    }
  }
  // How often agents got in each other's way, over whole runs: percent of all samples (or
  // moves), and agents holding a shared goal per run.
  std::ostringstream events_md;
  events_md << "| configuration | duplicate samples | revisits | shared goals per run | detours "
               "| blocked moves |\n|---|---|---|---|---|---|\n";
  const char* event_names[] = {"duplicate_samples_pct", "revisits_pct", "shared_goals_per_run",
                               "detours_pct", "blocked_pct"};
  for (const ConfigResults& c : results.configs) {
    if (c.runs.empty() || c.weight_variant) continue;
    std::vector<std::vector<double>> per_map(5);
    for (const std::vector<StepMetrics>& run : c.runs) {
      double totals[5] = {0, 0, 0, 0, 0};
      for (const StepMetrics& step : run) {
        totals[0] += step.events.duplicate_samples;
        totals[1] += step.events.revisits;
        totals[2] += step.events.shared_goals;
        totals[3] += step.events.detours;
        totals[4] += step.events.blocked;
      }
      const double samples = run.empty() ? 1.0 : static_cast<double>(run.back().cumulative);
      for (int e = 0; e < 5; ++e)
        per_map[e].push_back(e == 2 ? totals[e] : 100.0 * totals[e] / samples);
    }
    events_md << "| " << ConfigurationLabel(c.spec) << " |";
    for (int e = 0; e < 5; ++e) {
      const metrics::SampleSummary s = metrics::Summarise(per_map[e]);
      t1csv << c.spec.Key() << "," << c.maps.size() << ",100," << event_names[e] << "," << s.mean
            << "," << s.sd << "\n";
      events_md << " " << Fixed(s.mean, 2) << (e == 2 ? "" : " %") << " |";
    }
    events_md << "\n";
  }
  t1md << "\nAgents in each other's way (whole runs, mean over maps; percentages of all "
          "samples):\n\n"
       << events_md.str();
  return {t1csv.str(), t1md.str()};
}

Table IntervalTable(const StudyResults& results) {
  const auto& milestones = results.config.simulation.milestones_percent;
  std::ostringstream ci_csv, ci_md;
  ci_csv << "configuration,maps,milestone_percent,metric,mean,ci95_low,ci95_high\n";
  ci_csv.precision(9);
  ci_md << "| configuration | T |";
  for (int m = 0; m < kMetricCount; ++m) ci_md << " " << MetricName(m) << " |";
  ci_md << "\n|---|---|";
  for (int m = 0; m < kMetricCount; ++m) ci_md << "---|";
  ci_md << "\n";
  uint64_t stream = 0;
  for (const ConfigResults& c : results.configs) {
    if (c.runs.empty() || c.weight_variant) continue;
    for (size_t k = 0; k < milestones.size(); ++k) {
      ci_md << "| " << ConfigurationLabel(c.spec) << " | " << milestones[k] << "% |";
      for (int m = 0; m < kMetricCount; ++m) {
        const std::vector<double>& v = c.milestone_values[m][k];
        const metrics::Interval ci = metrics::BootstrapMeanInterval(
            v, 0.95, 2000, Random::Derive(results.config.seed, 0xB007 + stream++));
        const double mean = metrics::Summarise(v).mean;
        ci_csv << c.spec.Key() << "," << c.maps.size() << "," << milestones[k] << ","
               << MetricName(m) << "," << mean << "," << ci.low << "," << ci.high << "\n";
        const int digits = m < 5 ? 2 : 1;
        ci_md << " " << Fixed(mean, digits) << " [" << Fixed(ci.low, digits) << ", "
              << Fixed(ci.high, digits) << "] |";
      }
      ci_md << "\n";
    }
  }
  return {ci_csv.str(), ci_md.str()};
}

std::string AggregateRows(const StudyResults& results) {
  std::ostringstream aggregate;
  {
    const std::vector<AggregateRow> welch = AggregateSseTest(results, 0.10);
    const std::vector<AggregateRow> student =
        AggregateSseTest(results, 0.10, {TestKind::kStudent, false});
    const std::vector<AggregateRow> paired =
        AggregateSseTest(results, 0.10, {TestKind::kPaired, false});
    const std::vector<AggregateRow> reverse =
        AggregateSseTest(results, 0.10, {TestKind::kStudent, true});
    for (size_t k = 0; k < welch.size(); ++k) {
      aggregate << "| T=" << welch[k].milestone << "% | " << Fixed(welch[k].mean_sbs, 1) << " | "
                << Fixed(welch[k].mean_ptp, 1) << " | " << welch[k].n << " | "
                << FormatPValue(welch[k].p_value) << " | " << FormatPValue(student[k].p_value)
                << " | " << FormatPValue(paired[k].p_value) << " | "
                << FormatPValue(reverse[k].p_value) << " |\n";
    }
  }

  return aggregate.str();
}

TestsBothWays EveryTestBothWays(const StudyResults& results) {
  std::ostringstream all_tests, reverse_md;
  all_tests << "table,direction,test,comparison,milestone_percent,metric,mean_a,mean_b,p_value,"
               "rejected_bh\n";
  all_tests.precision(9);
  std::map<std::string, int> rejections;
  for (int table : {2, 3}) {
    for (bool reverse : {false, true}) {
      for (TestKind kind : {TestKind::kWelch, TestKind::kStudent, TestKind::kPaired}) {
        const TestOptions options{kind, reverse};
        const std::vector<TestRow> rows = table == 2
                                              ? SbsVersusPtp(results, 0.10, 0.05, options)
                                              : AgentsVersusHalf(results, 0.05, 0.05, options);
        const std::string direction = table == 2 ? (reverse ? "ptp_beats_sbs" : "sbs_beats_ptp")
                                                 : (reverse ? "half_beats_n" : "n_beats_half");
        int rejected = 0;
        for (const TestRow& r : rows) {
          all_tests << table << "," << direction << "," << TestKindName(kind) << "," << r.label
                    << "," << r.milestone << "," << MetricName(r.metric) << "," << r.mean_a << ","
                    << r.mean_b << "," << r.p_value << "," << (r.rejected ? 1 : 0) << "\n";
          rejected += r.rejected ? 1 : 0;
        }
        rejections[std::to_string(table) + " " + direction + " " + TestKindName(kind)] = rejected;
        if (reverse && kind == TestKind::kStudent) {
          reverse_md << "### Table " << table << " reversed (" << direction << ", Student's t)\n\n"
                     << TestTableMarkdown(results, rows) << "\n";
        }
      }
    }
  }
  std::ostringstream rejections_md;
  rejections_md << "| table | H1 | Welch | Student | paired |\n|---|---|---|---|---|\n";
  for (const char* row :
       {"2 sbs_beats_ptp", "2 ptp_beats_sbs", "3 n_beats_half", "3 half_beats_n"}) {
    rejections_md << "| " << std::string(row).substr(0, 1) << " | " << std::string(row).substr(2)
                  << " |";
    for (const char* kind : {"welch", "student", "paired"}) {
      rejections_md << " " << rejections[std::string(row) + " " + kind] << " |";
    }
    rejections_md << "\n";
  }

  return {all_tests.str(), reverse_md.str(), rejections_md.str()};
}

}  // namespace bionic::study
