#include "study/study_report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "core/atomic_file.h"
#include "core/random.h"
#include "metrics/hypothesis.h"
#include "study/ablation.h"
#include "study/comparisons.h"
#include "study/report_tables.h"
#include "study/run_store.h"
#include "study/study_runner.h"
#include "study/svg_plot.h"

namespace bionic::study {

namespace fs = std::filesystem;

const char* MetricName(int metric) {
  static const char* names[] = {"CA50", "CA75", "CA90", "CA95", "CA99", "SSE"};
  return names[metric];
}

double MetricValue(const metrics::MapScore& score, int metric) {
  return metric < 5 ? score.ca[static_cast<size_t>(metric)] : score.sse;
}

std::string Fixed(double v, int digits) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.*f", digits, v);
  return buffer;
}

namespace {

// When the variogram is refitted: Algorithm 1 krigs once per time step with all of the step's
// readings; async time (and the old lockstep reading) refits after every reading.
std::string KrigingCadence(const SimulationOptions& sim) {
  if (sim.time == TimeModel::kAsync) return "after every reading";
  if (sim.lockstep_kriging == LockstepKriging::kPerReading) {
    return "after every reading (lockstep kriging \"reading\")";
  }
  return "once per time step, with all of the step's readings";
}

// Said only when a run can reach the switch to a moving neighbourhood within its budget.
std::string NeighbourhoodSentence(const StudyConfig& config) {
  const geostat::LocalKrigingSwitch& local = config.simulation.local_kriging;
  const size_t cells = static_cast<size_t>(config.width) * static_cast<size_t>(config.height);
  const size_t most_global = local.MostGlobalReadings(cells);
  if (most_global >= static_cast<size_t>(config.simulation.total_steps)) return "";
  return " From " + std::to_string(most_global + 1) +
         " readings on, each cell is kriged from its " + std::to_string(local.neighbourhood.nmax) +
         " nearest locations (a moving neighbourhood).";
}

double Quantile(std::vector<double> v, double q) {
  return metrics::Percentile(std::move(v), q * 100);
}

struct Curves {
  std::vector<double> x;
  // stats[m]: mean, sd, min, p05, q25, median, q75, p95, max — each a vector over steps.
  std::vector<std::array<std::vector<double>, 9>> stats;
};

Curves ComputeCurves(const ConfigResults& c) {
  Curves curves;
  curves.stats.resize(kMetricCount);
  if (c.runs.empty()) return curves;
  const size_t steps = c.runs.front().size();
  for (size_t s = 0; s < steps; ++s) {
    curves.x.push_back(c.runs.front()[s].cumulative);
    for (int m = 0; m < kMetricCount; ++m) {
      std::vector<double> v;
      for (const auto& run : c.runs) v.push_back(MetricValue(run[s].score, m));
      const metrics::SampleSummary summary = metrics::Summarise(v);
      const double values[9] = {summary.mean,      summary.sd,        Quantile(v, 0.0),
                                Quantile(v, 0.05), Quantile(v, 0.25), Quantile(v, 0.5),
                                Quantile(v, 0.75), Quantile(v, 0.95), Quantile(v, 1.0)};
      for (int k = 0; k < 9; ++k) curves.stats[m][k].push_back(values[k]);
    }
  }
  return curves;
}

std::string CurvesCsv(const Curves& curves) {
  static const char* kStat[] = {"mean", "sd", "min", "p05", "q25", "median", "q75", "p95", "max"};
  std::ostringstream csv;
  csv << "cumulative_steps";
  for (int m = 0; m < kMetricCount; ++m) {
    for (const char* s : kStat) csv << "," << MetricName(m) << "_" << s;
  }
  csv << "\n";
  csv.precision(9);
  for (size_t i = 0; i < curves.x.size(); ++i) {
    csv << curves.x[i];
    for (int m = 0; m < kMetricCount; ++m) {
      for (int k = 0; k < 9; ++k) csv << "," << curves.stats[m][k][i];
    }
    csv << "\n";
  }
  return csv.str();
}

std::string CaPlot(const std::string& title, const Curves& curves) {
  SvgChart chart(title, "cumulative steps (all agents)", "mean characterization accuracy");
  chart.SetYRange(0.0, 1.05);
  chart.Line({curves.x.front(), curves.x.back()}, {1.0, 1.0}, "#000000", "optimum", true);
  for (int m = 0; m < 5; ++m)
    chart.Line(curves.x, curves.stats[m][0], SeriesColour(m), MetricName(m));
  return chart.Render();
}

std::string SsePlot(const std::string& title, const Curves& curves) {
  SvgChart chart(title, "cumulative steps (all agents)", "SSE");
  const auto& s = curves.stats[5];
  chart.Band(curves.x, s[2], s[8], "#1f77b4", 0.12, "min–max");
  chart.Band(curves.x, s[3], s[7], "#1f77b4", 0.22, "5–95 %");
  chart.Band(curves.x, s[4], s[6], "#1f77b4", 0.40, "IQR");
  chart.Line(curves.x, s[5], "#0b3d66", "median");
  return chart.Render();
}

std::string ComparisonPlot(const StudyResults& results, const std::vector<Curves>& all,
                           int metric) {
  SvgChart chart(std::string("Mean ") + MetricName(metric) + " by configuration",
                 "cumulative steps (all agents)", MetricName(metric));
  if (metric < 5) chart.SetYRange(0.0, 1.05);
  size_t colour = 0;
  for (size_t i = 0; i < results.configs.size(); ++i) {
    if (all[i].x.empty() || results.configs[i].weight_variant) continue;
    chart.Line(all[i].x, all[i].stats[metric][metric < 5 ? 0 : 5], SeriesColour(colour),
               ConfigurationLabel(results.configs[i].spec), colour >= 8);
    ++colour;
  }
  return chart.Render();
}

}  // namespace

StatusOr<StudyResults> LoadResults(const StudyConfig& config) {
  StudyResults results;
  results.config = config;
  const RunStore store(config.out_dir);
  for (const RunSpec& spec : config.runs) {
    ConfigResults c;
    c.spec = spec;
    const int steps = config.simulation.total_steps / spec.agents;
    for (int m = 0; m < config.maps; ++m) {
      StatusOr<std::vector<StepMetrics>> run = store.Read(spec.Key(), m);
      if (!run.ok() || static_cast<int>(run->size()) != steps) continue;
      c.maps.push_back(m);
      c.runs.push_back(std::move(run).value());
    }
    c.milestone_values.assign(kMetricCount, std::vector<std::vector<double>>(
                                                config.simulation.milestones_percent.size()));
    for (size_t k = 0; k < config.simulation.milestones_percent.size(); ++k) {
      const int step = MilestoneStep(config.simulation.milestones_percent[k],
                                     config.simulation.total_steps, spec.agents);
      for (const auto& run : c.runs) {
        for (int m = 0; m < kMetricCount; ++m) {
          c.milestone_values[m][k].push_back(MetricValue(run[step - 1].score, m));
        }
      }
    }
    results.configs.push_back(std::move(c));
  }
  for (ConfigResults& c : results.configs) {
    for (const ConfigResults& other : results.configs) {
      if (&other != &c && other.spec.strategy == c.spec.strategy &&
          other.spec.agents == c.spec.agents && other.spec.obstacles == c.spec.obstacles) {
        c.weight_variant = true;
      }
    }
  }
  return results;
}

size_t MissingRunCount(const StudyResults& results) {
  size_t missing = 0;
  for (const ConfigResults& c : results.configs) {
    missing += static_cast<size_t>(results.config.maps) - c.maps.size();
  }
  return missing;
}

StatusOr<std::vector<double>> TrendShares(const StudyConfig& config) {
  std::vector<double> shares;
  for (int m = 0; m < config.maps; ++m) {
    char name[32];
    std::snprintf(name, sizeof name, "map_%03d.json", m);
    const fs::path path = fs::path(config.out_dir) / "fields" / name;
    std::ifstream in(path);
    const nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
    if (!j.is_discarded() && j.contains("trend_share") && j.at("trend_share").is_number()) {
      shares.push_back(j.at("trend_share").get<double>());
      continue;
    }
    StatusOr<fields::Field> field = StudyMap(config, m);
    if (!field.ok()) return field.status();
    shares.push_back(fields::PlanarTrendShare(*field));
  }
  return shares;
}

StatusOr<std::string> WriteFactorialRanking(const StudyResults& results, size_t top) {
  struct Ranked {
    const ConfigResults* config;
    double score;
    std::vector<double> ca_mean;  // per milestone, mean over CA levels
    double sse_final;
  };
  std::vector<Ranked> ranked;
  const size_t milestones = results.config.simulation.milestones_percent.size();
  for (const ConfigResults& c : results.configs) {
    if (!c.weight_variant || c.runs.empty()) continue;
    Ranked r{&c, 0.0, {}, 0.0};
    for (size_t k = 0; k < milestones; ++k) {
      double sum = 0.0;
      for (int m = 0; m < 5; ++m) sum += metrics::Summarise(c.milestone_values[m][k]).mean;
      r.ca_mean.push_back(sum / 5.0);
      r.score += sum / 5.0 / static_cast<double>(milestones);
    }
    r.sse_final = metrics::Summarise(c.milestone_values[5][milestones - 1]).mean;
    ranked.push_back(r);
  }
  std::stable_sort(ranked.begin(), ranked.end(),
                   [](const Ranked& a, const Ranked& b) { return a.score > b.score; });
  std::ostringstream csv, md;
  csv << "rank,expected_value,uncertainty,prefer_center,prefer_closeness,prefer_current_goal,"
         "step_cost,maps,score";
  for (int p : results.config.simulation.milestones_percent) csv << ",mean_ca_t" << p;
  csv << ",sse_final\n";
  md << "| rank | expected value | uncertainty | centre | closeness | current goal | score | "
        "SSE at 100 % |\n|---|---|---|---|---|---|---|---|\n";
  for (size_t i = 0; i < ranked.size(); ++i) {
    const search::SbsWeights w =
        ranked[i].config->spec.EffectiveWeights(results.config.simulation.goal_weight);
    csv << i + 1 << "," << w.expected_value << "," << w.uncertainty << "," << w.prefer_center << ","
        << w.prefer_closeness << "," << w.prefer_current_goal << "," << w.step_cost << ","
        << ranked[i].config->maps.size() << "," << ranked[i].score;
    for (double v : ranked[i].ca_mean) csv << "," << v;
    csv << "," << ranked[i].sse_final << "\n";
    if (i < top) {
      md << "| " << i + 1 << " | " << w.expected_value << " | " << w.uncertainty << " | "
         << w.prefer_center << " | " << w.prefer_closeness << " | " << w.prefer_current_goal
         << " | " << Fixed(ranked[i].score, 4) << " | " << Fixed(ranked[i].sse_final, 1) << " |\n";
    }
  }
  BIONIC_RETURN_IF_ERROR(WriteFileAtomically(
      (fs::path(results.config.out_dir) / "factorial.csv").string(), csv.str()));
  return md.str();
}

namespace {

// The curves of every configuration and their plots, and the comparison plots.
Status WriteCurvesAndPlots(const StudyResults& results, const fs::path& out) {
  std::vector<Curves> all;
  for (const ConfigResults& c : results.configs) {
    all.push_back(ComputeCurves(c));
    if (c.runs.empty()) continue;
    const std::string key = c.spec.Key();
    BIONIC_RETURN_IF_ERROR(
        WriteFileAtomically((out / "curves" / (key + ".csv")).string(), CurvesCsv(all.back())));
    if (!c.weight_variant) {
      BIONIC_RETURN_IF_ERROR(WriteFileAtomically((out / "plots" / ("ca_" + key + ".svg")).string(),
                                                 CaPlot(ConfigurationLabel(c.spec), all.back())));
      BIONIC_RETURN_IF_ERROR(
          WriteFileAtomically((out / "plots" / ("sse_" + key + ".svg")).string(),
                              SsePlot(ConfigurationLabel(c.spec) + ": SSE", all.back())));
    }
  }
  for (int m : {2, 4, 5}) {
    BIONIC_RETURN_IF_ERROR(WriteFileAtomically(
        (out / "plots" / (std::string("compare_") + MetricName(m) + ".svg")).string(),
        ComparisonPlot(results, all, m)));
  }

  return Status::Ok();
}

// The paper's aggregate SSE test: SBS against PtP over all agent counts, pooling as
// "the mean of means and the mean of variances", n = 100 maps × agent counts.
// What the study is: its maps, budget, kriging and readings, how planar its fields are, and
// whether runs are missing.
std::string ReportHeader(const StudyResults& results, const std::vector<double>& shares,
                         double wall_seconds) {
  const metrics::SampleSummary trend = metrics::Summarise(shares);
  std::ostringstream md;
  md << "# Simulation study report\n\n";
  md << "Maps: " << results.config.maps
     << " fractional Brownian fields (H = " << results.config.hurst << ", " << results.config.width
     << " × " << results.config.height << " cells, seed " << results.config.seed << ", transform "
     << results.config.map_transform << "). Budget: " << results.config.simulation.total_steps
     << " steps over all agents. Kriging: spherical, refitted "
     << KrigingCadence(results.config.simulation)
     << ", maps rebuilt when the fit moves by more than "
     << results.config.simulation.rebuild_tolerance * 100 << " %."
     << NeighbourhoodSentence(results.config) << "\n\n";
  const SimulationOptions& sim = results.config.simulation;
  md << "Readings of the paper: field generator " << results.config.field_generator
     << (results.config.field_generator == "window"
             ? " (factor " + std::to_string(results.config.window_factor) + ")"
             : std::string())
     << ", CA threshold " << metrics::CaThresholdName(sim.ca_threshold) << ", spiral "
     << (sim.spiral_whole_square ? "square" : "inscribed") << ", start " << sim.start.Name()
     << ", current-goal weight " << sim.goal_weight.Name() << ", PtP route "
     << search::PtpRouteName(sim.ptp_route) << ", time " << TimeModelName(sim.time) << ".\n\n";
  md << "Share of each field's variance in its planar trend (R² of the least-squares plane; "
        "per map in fields.csv): mean "
     << Fixed(trend.mean, 3) << ", sd " << Fixed(trend.sd, 3) << ", median "
     << Fixed(metrics::Percentile(shares, 50), 3) << ", max "
     << Fixed(metrics::Percentile(shares, 100), 3) << ".\n\n";
  if (wall_seconds > 0)
    md << "Wall time of this invocation: " << Fixed(wall_seconds, 0) << " s.\n\n";
  if (const size_t missing = MissingRunCount(results); missing > 0) {
    md << "**Incomplete:** " << missing << " of " << results.config.maps * results.configs.size()
       << " runs have no result yet; every figure below covers only the runs that have "
          "finished.\n\n";
  }
  return md.str();
}

// Any other strategy of the study against SBS, as Table 2 tests PtP, in both directions.
Status WriteOtherStrategies(const StudyResults& results, const fs::path& out, std::ostream& md) {
  for (const std::string& other : OtherStrategies(results)) {
    const search::StrategyInfo* info = search::FindStrategy(other);
    const std::string label = info != nullptr ? info->label : other;
    const std::vector<TestRow> beats = SbsVersus(results, other, 0.10, 0.05);
    const std::vector<TestRow> beaten =
        SbsVersus(results, other, 0.10, 0.05, {TestKind::kWelch, true});
    BIONIC_RETURN_IF_ERROR(
        WriteFileAtomically((out / ("table2_" + other + ".csv")).string(), TestTableCsv(beats)));
    BIONIC_RETURN_IF_ERROR(WriteFileAtomically(
        (out / ("table2_" + other + "_reverse.csv")).string(), TestTableCsv(beaten)));
    md << "## Table 2 against " << label << ": p-values for \"SBS outperforms " << label
       << " by at least 10 %\"\n\n"
       << TestTableMarkdown(results, beats) << "\n"
       << "And the reverse, \"" << label << " outperforms SBS by at least 10 %\":\n\n"
       << TestTableMarkdown(results, beaten) << "\n";
  }
  return Status::Ok();
}

std::string PlotsSection(const StudyResults& results) {
  std::ostringstream md;
  md << "## Plots\n\n";
  for (int m : {2, 4, 5}) {
    md << "![" << MetricName(m) << "](plots/compare_" << MetricName(m) << ".svg)\n\n";
  }
  for (const ConfigResults& c : results.configs) {
    if (c.runs.empty() || c.weight_variant) continue;
    md << "### " << ConfigurationLabel(c.spec) << " (" << c.maps.size() << " maps)\n\n"
       << "![CA](plots/ca_" << c.spec.Key() << ".svg) ![SSE](plots/sse_" << c.spec.Key()
       << ".svg)\n\n";
  }
  return md.str();
}

}  // namespace

Status WriteReport(const StudyResults& results, double wall_seconds) {
  const fs::path out(results.config.out_dir);
  std::error_code ec;
  fs::create_directories(out / "curves", ec);
  fs::create_directories(out / "plots", ec);
  if (ec) return Status::Unavailable("cannot create folders in " + out.string());
  BIONIC_RETURN_IF_ERROR(WriteCurvesAndPlots(results, out));
  const Table t1 = MeanTable(results);
  BIONIC_RETURN_IF_ERROR(WriteFileAtomically((out / "table1.csv").string(), t1.csv));
  BIONIC_RETURN_IF_ERROR(WriteFileAtomically((out / "table1.md").string(), t1.md));
  const std::vector<TestRow> t2 = SbsVersusPtp(results, 0.10, 0.05);
  const std::vector<TestRow> t3 = AgentsVersusHalf(results, 0.05, 0.05);
  BIONIC_RETURN_IF_ERROR(WriteFileAtomically((out / "table2.csv").string(), TestTableCsv(t2)));
  BIONIC_RETURN_IF_ERROR(WriteFileAtomically((out / "table3.csv").string(), TestTableCsv(t3)));
  const std::string aggregate = AggregateRows(results);
  const TestsBothWays tests = EveryTestBothWays(results);
  BIONIC_RETURN_IF_ERROR(WriteFileAtomically((out / "tests_all.csv").string(), tests.csv));
  const Table ci = IntervalTable(results);
  BIONIC_RETURN_IF_ERROR(WriteFileAtomically((out / "table1_ci.csv").string(), ci.csv));
  // How much of each field is a plane (the linear correction's trend shows here).
  StatusOr<std::vector<double>> shares = TrendShares(results.config);
  if (!shares.ok()) return shares.status();
  std::ostringstream trend_csv;
  trend_csv << "map,trend_share\n";
  trend_csv.precision(9);
  for (size_t m = 0; m < shares->size(); ++m) trend_csv << m << "," << (*shares)[m] << "\n";
  BIONIC_RETURN_IF_ERROR(WriteFileAtomically((out / "fields.csv").string(), trend_csv.str()));

  std::ostringstream md;
  md << ReportHeader(results, *shares, wall_seconds);
  md << "## Table 1: mean (standard deviation) at "
     << results.config.simulation.milestones_percent.size() << " milestones\n\n"
     << t1.md << "\n";
  md << "## Table 2: p-values for \"SBS outperforms PtP by at least 10 %\"\n\n"
     << "One-sided Welch t-tests; **✓**: H0 rejected at α = 0.05 after Benjamini–Hochberg over "
        "the table.\n\n"
     << TestTableMarkdown(results, t2) << "\n";
  md << "## Table 3: p-values for \"SBS at N agents outperforms SBS at N/2 by at least 5 %\"\n\n"
     << TestTableMarkdown(results, t3) << "\n";
  BIONIC_RETURN_IF_ERROR(WriteOtherStrategies(results, out, md));
  md << "## Aggregate SSE test (SBS vs PtP, all agent counts, 10 % margin)\n\n"
     << "p of H1 \"SBS's SSE at least 10 % below PtP's\" by Welch's, Student's and the paired "
        "test, and of the reverse (PtP's 10 % below SBS's, Student's).\n\n"
     << "| milestone | mean SSE SBS | mean SSE PtP | n per side | p Welch | p Student | p paired "
        "| p reverse |\n|---|---|---|---|---|---|---|---|\n"
     << aggregate << "\n";
  md << "## Every test in both directions\n\n"
     << "Rejections after Benjamini–Hochberg (α = 0.05, over each table) of each H1, with each "
        "test (every p-value in tests_all.csv):\n\n"
     << tests.rejections_md << "\n"
     << tests.reversed_md;
  md << "## Table 1 with bootstrap 95 % intervals of the means\n\n"
     << "2000 resamples of the maps, percentile intervals, seeded by the study's seed.\n\n"
     << ci.md << "\n";
  // The paper's claims for this study alone (the ablation puts several studies side by side).
  md << "## Claims of the paper's Results\n\n"
     << "One-sided Student's t, Benjamini–Hochberg at α = 0.05 over each table; ✓ reproduced, ✗ "
        "not, ? runs missing (`bionic study --ablation` puts several readings side by side).\n\n"
     << ClaimsTable({"this study"}, {results}) << "\n";
  md << PlotsSection(results);
  return WriteFileAtomically((out / "report.md").string(), md.str());
}

}  // namespace bionic::study
