#include "study/ablation.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "core/atomic_file.h"
#include "core/random.h"
#include "metrics/hypothesis.h"
#include "study/comparisons.h"
#include "study/paper_strategies.h"
#include "study/run_store.h"

namespace bionic::study {

namespace fs = std::filesystem;

namespace {

bool Everything(const RunSpec&) { return true; }
bool NotSpiral(const RunSpec& r) { return r.strategy != paper::kSpiral; }

const ConfigResults* Find(const StudyResults& results, const std::string& strategy, int agents,
                          const std::string& obstacles = "none") {
  for (const ConfigResults& c : results.configs) {
    if (c.spec.strategy == strategy && c.spec.agents == agents && c.spec.obstacles == obstacles &&
        !c.weight_variant && !c.maps.empty()) {
      return &c;
    }
  }
  return nullptr;
}

size_t MilestoneIndex(const StudyResults& results, int percent) {
  const auto& m = results.config.simulation.milestones_percent;
  return static_cast<size_t>(std::find(m.begin(), m.end(), percent) - m.begin());
}

// Mean of metric `metric` at milestone `percent` (NaN when missing).
double Mean(const StudyResults& results, const ConfigResults* c, int metric, int percent) {
  const size_t k = MilestoneIndex(results, percent);
  if (!c || k >= results.config.simulation.milestones_percent.size()) return NAN;
  return metrics::Summarise(c->milestone_values[metric][k]).mean;
}

// "9.3 [7.1, 11.8]": the mean of metric `metric` at milestone `percent` with its bootstrap 95 %
// interval (2000 resamples of the maps, seeded by the study's seed, the configuration, the
// metric and the milestone, so a claims table is the same bytes every time it is made).
std::string MeanAndInterval(const StudyResults& results, const ConfigResults* c, int metric,
                            int percent, int digits) {
  const size_t k = MilestoneIndex(results, percent);
  if (!c || k >= results.config.simulation.milestones_percent.size()) return "?";
  const std::vector<double>& v = c->milestone_values[metric][k];
  const uint64_t stream = static_cast<uint64_t>(c->spec.agents) * 7919 +
                          static_cast<uint64_t>(search::StrategyIndex(c->spec.strategy)) * 104729 +
                          static_cast<uint64_t>(metric) * 31 + static_cast<uint64_t>(percent);
  const metrics::Interval ci =
      metrics::BootstrapMeanInterval(v, 0.95, 2000, Random::Derive(results.config.seed, stream));
  return Fixed(metrics::Summarise(v).mean, digits) + " [" + Fixed(ci.low, digits) + ", " +
         Fixed(ci.high, digits) + "]";
}

// Mean of a metric's curve at the step whose cumulative count is the first ≥ `cumulative`.
double CurveMean(const ConfigResults* c, int metric, int cumulative) {
  if (!c || c->runs.empty()) return NAN;
  double sum = 0.0;
  for (const std::vector<StepMetrics>& run : c->runs) {
    size_t s = 0;
    while (s + 1 < run.size() && run[s].cumulative < cumulative) ++s;
    sum += MetricValue(run[s].score, metric);
  }
  return sum / static_cast<double>(c->runs.size());
}

ClaimCell Unknown(const std::string& why) { return {false, false, why}; }

int Rejections(const std::vector<TestRow>& rows, int milestone = -1) {
  int n = 0;
  for (const TestRow& r : rows) n += r.rejected && (milestone < 0 || r.milestone == milestone);
  return n;
}

constexpr TestOptions kStudent{TestKind::kStudent, false};
constexpr TestOptions kStudentReverse{TestKind::kStudent, true};

}  // namespace

StatusOr<AblationSet> ParseAblationSet(const std::string& name) {
  if (name == "readings") return AblationSet::kReadings;
  if (name == "team") return AblationSet::kTeam;
  return Status::InvalidArgument("ablation set must be readings or team, not '" + name + "'");
}

StudyConfig AblationBase(AblationSet set) {
  return set == AblationSet::kTeam ? StudyConfig::PaperTeamBase()
                                   : StudyConfig::PaperFirstReadings();
}

namespace {

// A start rule parsed from a name known to be valid.
search::StartRule Start(const char* name) { return *search::StartRule::Parse(name); }
search::GoalWeightRule GoalWeight(const char* name) { return *search::GoalWeightRule::Parse(name); }
bool TeamOfSeveral(const RunSpec& r) { return r.strategy != paper::kSpiral && r.agents > 1; }
// The paper's rule already gives 10 below four agents.
bool GoalWeightAboveTwo(const RunSpec& r) {
  return r.strategy != paper::kSpiral && !r.weights && r.agents >= 4;
}

std::vector<AblationVariant> TeamVariants() {
  auto start = [](const char* rule) {
    return [rule](StudyConfig* c) { c->simulation.start = Start(rule); };
  };
  auto hurst = [](double h) { return [h](StudyConfig* c) { c->hurst = h; }; };
  return {
      {"base", "the base configuration", [](StudyConfig*) {}, Everything},
      {"goal-fixed-10", "--goal-weight fixed:10",
       [](StudyConfig* c) { c->simulation.goal_weight = GoalWeight("fixed:10"); },
       GoalWeightAboveTwo},
      {"goal-tuned", "--goal-weight tuned",
       [](StudyConfig* c) { c->simulation.goal_weight = GoalWeight("tuned"); }, NotSpiral},
      {"start-spread", "--start spread", start("spread"), TeamOfSeveral},
      {"start-ring", "--start ring:20", start("ring:20"), TeamOfSeveral},
      {"ring-fixed-10", "--start ring:20 --goal-weight fixed:10",
       [](StudyConfig* c) {
         c->simulation.start = Start("ring:20");
         c->simulation.goal_weight = GoalWeight("fixed:10");
       },
       TeamOfSeveral},
      {"ring-tuned", "--start ring:20 --goal-weight tuned",
       [](StudyConfig* c) {
         c->simulation.start = Start("ring:20");
         c->simulation.goal_weight = GoalWeight("tuned");
       },
       NotSpiral},
      // --paper's team readings: the sweep's weight was tuned for this start.
      {"spread-tuned", "--start spread --goal-weight tuned",
       [](StudyConfig* c) {
         c->simulation.start = Start("spread");
         c->simulation.goal_weight = GoalWeight("tuned");
       },
       NotSpiral},
      {"ptp-line", "--ptp-route line",
       [](StudyConfig* c) { c->simulation.ptp_route = search::PtpRoute::kLine; },
       [](const RunSpec& r) { return r.strategy == paper::kPtp; }},
      // Not readings of the paper (it says 0.7): how much its claims depend on the roughness.
      {"hurst-0.5", "--hurst 0.5", hurst(0.5), Everything},
      {"hurst-0.9", "--hurst 0.9", hurst(0.9), Everything},
  };
}

}  // namespace

std::vector<AblationVariant> AblationVariants(AblationSet set) {
  if (set == AblationSet::kTeam) return TeamVariants();
  auto field = [](const char* generator) {
    return [generator](StudyConfig* c) { c->field_generator = generator; };
  };
  return {
      {"base", "the base configuration", [](StudyConfig*) {}, Everything},
      {"field-product", "--field-generator product", field("product"), Everything},
      {"field-window", "--field-generator window", field("window"), Everything},
      {"ca-own", "--ca-threshold own",
       [](StudyConfig* c) { c->simulation.ca_threshold = metrics::CaThreshold::kOwn; }, Everything},
      {"spiral-square", "--spiral square",
       [](StudyConfig* c) { c->simulation.spiral_whole_square = true; },
       [](const RunSpec& r) { return r.strategy == paper::kSpiral; }},
      {"start-spread", "--start spread",
       [](StudyConfig* c) { c->simulation.start = Start("spread"); }, NotSpiral},
      {"start-edges", "--start edges", [](StudyConfig* c) { c->simulation.start = Start("edges"); },
       NotSpiral},
      {"time-async", "--time async", [](StudyConfig* c) { c->simulation.time = TimeModel::kAsync; },
       [](const RunSpec& r) { return r.agents > 1; }},
      {"kriging-per-reading", "--lockstep-kriging reading",
       [](StudyConfig* c) { c->simulation.lockstep_kriging = LockstepKriging::kPerReading; },
       [](const RunSpec& r) { return r.agents > 1; }},
      // 0.01, not 0: rebuilding the planner's structures on every change costs about ten times
      // as much per run, and a tolerance of 0.01 leaves the SSE all but unchanged.
      {"rebuild-0.01", "--rebuild-tolerance 0.01",
       [](StudyConfig* c) { c->simulation.rebuild_tolerance = 0.01; }, Everything},
      {"ptp-no-goal-term", "--ptp-goal no-current-goal",
       [](StudyConfig* c) { c->simulation.team.ptp_current_goal_term = false; },
       [](const RunSpec& r) { return r.strategy == paper::kPtp; }},
      // Judged before the results: the listing the paper adapted, the threshold its random
      // baselines need, the spiral that "completes a search of the domain", Algorithm 1's
      // lockstep time from the centre, and the map kept close to a fresh kriging every step.
      {"faithful",
       "--field-generator product --ca-threshold own --spiral square --rebuild-tolerance 0.01",
       [](StudyConfig* c) {
         c->field_generator = "product";
         c->simulation.ca_threshold = metrics::CaThreshold::kOwn;
         c->simulation.spiral_whole_square = true;
         c->simulation.rebuild_tolerance = 0.01;
       },
       Everything},
  };
}

StudyConfig VariantConfig(const StudyConfig& base, const AblationVariant& variant) {
  StudyConfig config = base;
  variant.apply(&config);
  config.out_dir = (fs::path(base.out_dir) / variant.name).string();
  if (!base.dump_dir.empty()) config.dump_dir = (fs::path(base.dump_dir) / variant.name).string();
  return config;
}

namespace {

// The paper's claims, each checked against a study's results.
ClaimCell ClaimAggregateSseGap(const StudyResults& r) {
  const std::vector<AggregateRow> rows = AggregateSseTest(r, 0.10, kStudent);
  if (rows.size() < 3) return Unknown("missing PtP/SBS runs");
  ClaimCell cell;
  cell.known = true;
  cell.reproduced = rows[0].p_value < 0.05 && rows[1].p_value < 0.05 && rows[2].p_value >= 0.05;
  cell.figure = "p = " + FormatPValue(rows[0].p_value) + " / " + FormatPValue(rows[1].p_value) +
                " / " + FormatPValue(rows[2].p_value);
  return cell;
}

ClaimCell ClaimEarlyCa99Ratio(const StudyResults& r) {
  std::string figure = "SBS/PtP CA99 (N4 T25, N4 T50, N8 T25, N8 T50):";
  int at_least_two = 0, known = 0;
  for (int n : {4, 8}) {
    for (int t : {25, 50}) {
      const double sbs = Mean(r, Find(r, paper::kSbs, n), 4, t);
      const double ptp = Mean(r, Find(r, paper::kPtp, n), 4, t);
      if (std::isnan(sbs) || std::isnan(ptp)) continue;
      ++known;
      const double ratio = ptp > 0 ? sbs / ptp : (sbs > 0 ? INFINITY : 1.0);
      at_least_two += ratio >= 2.0;
      figure += ' ';
      figure += std::isinf(ratio) ? std::string("∞") : Fixed(ratio, 2);
    }
  }
  if (known < 4) return Unknown("missing N = 4 or 8 runs");
  return ClaimCell{at_least_two >= 2, true, figure};
}

ClaimCell ClaimSbsBeatsPtpEarly(const StudyResults& r) {
  const std::vector<TestRow> rows = SbsVersusPtp(r, 0.10, 0.05, kStudent);
  if (rows.empty()) return Unknown("missing PtP/SBS runs");
  const int early = Rejections(rows, 25), mid = Rejections(rows, 50), late = Rejections(rows, 100);
  return ClaimCell{early > 0 && early >= late, true,
                   "rejections T25/T50/T100: " + std::to_string(early) + "/" + std::to_string(mid) +
                       "/" + std::to_string(late)};
}

ClaimCell ClaimMoreAgentsImproveSbs(const StudyResults& r) {
  std::string figure = "SSE T100 [95 % CI] N1/2/4/8:";
  double v[4];
  int i = 0;
  for (int n : {1, 2, 4, 8}) {
    v[i] = Mean(r, Find(r, paper::kSbs, n), 5, 100);
    if (std::isnan(v[i])) return Unknown("missing SBS runs");
    figure += ' ';
    figure += MeanAndInterval(r, Find(r, paper::kSbs, n), 5, 100, 1);
    ++i;
  }
  return ClaimCell{v[3] < v[0], true, figure};
}

ClaimCell ClaimMoreAgentsHelpEarly(const StudyResults& r) {
  const std::vector<TestRow> rows = AgentsVersusHalf(r, 0.05, 0.05, kStudent);
  if (rows.empty()) return Unknown("missing SBS runs");
  const int early = Rejections(rows, 25), late = Rejections(rows, 100);
  return ClaimCell{early > 0, true,
                   "rejections T25/T50/T100: " + std::to_string(early) + "/" +
                       std::to_string(Rejections(rows, 50)) + "/" + std::to_string(late)};
}

ClaimCell ClaimSixteenAgentsBurnIn(const StudyResults& r) {
  const double s16 = Mean(r, Find(r, paper::kSbs, 16), 5, 25);
  const double s8 = Mean(r, Find(r, paper::kSbs, 8), 5, 25);
  if (std::isnan(s16) || std::isnan(s8)) return Unknown("missing N = 8, 16");
  return ClaimCell{s16 > s8, true,
                   "SSE T25 N16 " + MeanAndInterval(r, Find(r, paper::kSbs, 16), 5, 25, 1) +
                       " vs N8 " + MeanAndInterval(r, Find(r, paper::kSbs, 8), 5, 25, 1)};
}

ClaimCell ClaimMethodsSimilarAtCa50(const StudyResults& r) {
  auto spread = [&](int t) {
    double lo = INFINITY, hi = -INFINITY;
    for (const ConfigResults& c : r.configs) {
      if (c.maps.empty() || c.weight_variant || c.spec.obstacles != "none") continue;
      const double v = Mean(r, &c, 0, t);
      lo = std::min(lo, v), hi = std::max(hi, v);
    }
    return hi > 0 ? (hi - lo) / hi : NAN;
  };
  const double early = spread(25), late = spread(100);
  if (std::isnan(late)) return Unknown("no runs");
  return ClaimCell{
      late <= 0.10 && late <= early, true,
      "(max − min)/max of mean CA50: T25 " + Fixed(early, 3) + ", T100 " + Fixed(late, 3)};
}

ClaimCell ClaimPtpNeverBetter(const StudyResults& r) {
  const std::vector<TestRow> rows = SbsVersusPtp(r, 0.10, 0.05, kStudentReverse);
  if (rows.empty()) return Unknown("missing PtP/SBS runs");
  const int n = Rejections(rows);
  return ClaimCell{n == 0, true,
                   std::to_string(n) + " of " + std::to_string(rows.size()) + " rejected"};
}

ClaimCell ClaimHalfNeverBetter(const StudyResults& r) {
  const std::vector<TestRow> rows = AgentsVersusHalf(r, 0.05, 0.05, kStudentReverse);
  if (rows.empty()) return Unknown("missing SBS runs");
  int inside = 0, outside = 0;
  for (const TestRow& row : rows) {
    if (!row.rejected) continue;
    (row.label == "N=16 vs 8" && row.milestone == 25 ? inside : outside) += 1;
  }
  return ClaimCell{
      outside == 0, true,
      "rejected elsewhere " + std::to_string(outside) + ", at N16 T25 " + std::to_string(inside)};
}

ClaimCell ClaimPtpPlateausSbsDoesNot(const StudyResults& r) {
  // No gain at all in the first half counts as a plateau (ratio 0).
  auto ratio = [&](const char* s) {
    const ConfigResults* c = Find(r, s, 1);
    const int budget = r.config.simulation.total_steps;
    const double first = CurveMean(c, 4, 1), half = CurveMean(c, 4, budget / 2),
                 end = CurveMean(c, 4, budget);
    if (std::isnan(first)) return static_cast<double>(NAN);
    return (half - first) > 1e-9 ? (end - half) / (half - first) : 0.0;
  };
  const double ptp = ratio(paper::kPtp), sbs = ratio(paper::kSbs);
  if (std::isnan(ptp) || std::isnan(sbs)) return Unknown("missing N = 1 runs");
  return ClaimCell{
      ptp < 0.5 && sbs >= 0.5, true,
      "second-half / first-half CA99 gain: PtP " + Fixed(ptp, 2) + ", SBS " + Fixed(sbs, 2)};
}

ClaimCell ClaimObstaclesCostLittle(const StudyResults& r) {
  const double none = Mean(r, Find(r, paper::kSbs, 4), 5, 100);
  if (std::isnan(none)) return Unknown("missing SBS N = 4");
  std::string figure = "SSE change:";
  bool all = true;
  int known = 0;
  for (const char* o : {"edge_block", "blocks", "corridor"}) {
    const double v = Mean(r, Find(r, paper::kSbs, 4, o), 5, 100);
    if (std::isnan(v)) continue;
    ++known;
    const double change = (v - none) / none;
    all &= change <= 0.15;
    figure.append(" ").append(o).append(change >= 0 ? " +" : " ");
    figure.append(Fixed(100 * change, 0)).append(" %");
  }
  if (known == 0) return Unknown("missing obstacle runs");
  return ClaimCell{all, true, figure};
}

ClaimCell ClaimSpiralStrugglesHigh(const StudyResults& r) {
  const double sp = Mean(r, Find(r, paper::kSpiral, 1), 4, 100);
  const double sbs = Mean(r, Find(r, paper::kSbs, 1), 4, 100);
  const double ptp = Mean(r, Find(r, paper::kPtp, 1), 4, 100);
  if (std::isnan(sp) || std::isnan(sbs) || std::isnan(ptp)) return Unknown("missing N = 1");
  return ClaimCell{
      sp < sbs && sp < ptp, true,
      "CA99 spiral " + Fixed(sp, 3) + ", SBS " + Fixed(sbs, 3) + ", PtP " + Fixed(ptp, 3)};
}

ClaimCell ClaimTeamBeatsOnePerson(const StudyResults& r) {
  const double s16 = Mean(r, Find(r, paper::kSbs, 16), 5, 100);
  const double s1 = Mean(r, Find(r, paper::kSbs, 1), 5, 100);
  if (std::isnan(s16) || std::isnan(s1)) return Unknown("missing N = 1, 16");
  return ClaimCell{s16 < s1, true,
                   "SSE T100 N16 " + MeanAndInterval(r, Find(r, paper::kSbs, 16), 5, 100, 1) +
                       " vs N1 " + MeanAndInterval(r, Find(r, paper::kSbs, 1), 5, 100, 1)};
}

}  // namespace

std::vector<Claim> PaperClaims() {
  return {
      {"C1", "Aggregate SSE: SBS ≥ 10 % better than PtP at T = 25 % and 50 %, not at 100 %",
       "§Analysis: p = 3e-11, 1e-8, 0.51", ClaimAggregateSseGap},
      {"C2", "CA99 of SBS two to four times PtP's at N = 4 and 8, early (T = 25 %, 50 %)",
       "§Analysis, first-glance comparison", ClaimEarlyCa99Ratio},
      {"C3", "SBS beats PtP (Table 2), most at early milestones",
       "§Analysis, Table 2: \"SBS performs better at earlier temporal milestones\"",
       ClaimSbsBeatsPtpEarly},
      {"C4", "More agents improve SBS slightly (SSE at T = 100 %: N = 8 below N = 1)",
       "§SBS with multiple agents: \"improved slightly with an increasing number\"",
       ClaimMoreAgentsImproveSbs},
      {"C5", "More agents help early (Table 3 rejects at T = 25 %)",
       "§Analysis, Table 3; abstract: \"superlinear map reconstruction\"",
       ClaimMoreAgentsHelpEarly},
      {"C6", "SBS with 16 agents worse than with 8 early (burn-in)", "§SBS with multiple agents",
       ClaimSixteenAgentsBurnIn},
      {"C7", "All methods similar at CA50, especially at T = 100 %",
       "§Analysis, first-glance comparison", ClaimMethodsSimilarAtCa50},
      {"C8", "PtP never significantly better than SBS (Table 2 reversed)",
       "§Analysis: \"PtP was never statistically significantly better\"", ClaimPtpNeverBetter},
      {"C9", "N/2 never better than N, except N = 16 at T = 25 %", "§Analysis, Table 3 flipped",
       ClaimHalfNeverBetter},
      {"C10", "One agent: PtP's CA99 plateaus after T = 400, SBS's does not", "§SBS with one agent",
       ClaimPtpPlateausSbsDoesNot},
      {"C11", "Obstacles cost little (SBS, N = 4: every set within 15 % on SSE at T = 100 %)",
       "§Performance with obstacles", ClaimObstaclesCostLittle},
      {"C12",
       "The spiral struggles at high thresholds (CA99 at T = 100 % below SBS and PtP, N = 1)",
       "§Naive spiral", ClaimSpiralStrugglesHigh},
      {"C13", "A team beats one person: SBS's SSE at T = 100 % with 16 agents below one agent's",
       "Abstract: \"superlinear map reconstruction relative to the number of search agents\"",
       ClaimTeamBeatsOnePerson},
  };
}

std::string ClaimsMarkdown(const std::vector<std::string>& names,
                           const std::vector<std::string>& changes,
                           const std::vector<StudyResults>& results) {
  std::ostringstream md;
  md << "# Claims of the paper's Results, per reading\n\n";
  if (!results.empty()) {
    md << "Each variant is the base configuration with one switch changed (the last: the "
          "combination judged most faithful). Maps per configuration: "
       << results.front().config.maps
       << ". Tests: one-sided Student's t, Benjamini–Hochberg at α = 0.05 over each table. "
          "✓ reproduced, ✗ not, ? runs missing.\n\n";
  }
  md << "| variant | change |\n|---|---|\n";
  for (size_t v = 0; v < names.size(); ++v)
    md << "| " << names[v] << " | `" << changes[v] << "` |\n";
  md << "\n" << ClaimsTable(names, results);
  return md.str();
}

std::string ClaimsTable(const std::vector<std::string>& names,
                        const std::vector<StudyResults>& results) {
  const std::vector<Claim> claims = PaperClaims();
  std::ostringstream md;
  md << "| claim | paper |";
  for (const std::string& n : names) md << " " << n << " |";
  md << "\n|---|---|";
  for (size_t v = 0; v < names.size(); ++v) md << "---|";
  md << "\n";
  std::vector<int> reproduced(names.size(), 0);
  for (const Claim& claim : claims) {
    md << "| " << claim.id << " " << claim.statement << " | " << claim.source << " |";
    for (size_t v = 0; v < results.size(); ++v) {
      const ClaimCell cell = claim.evaluate(results[v]);
      md << " " << (!cell.known ? "?" : cell.reproduced ? "✓" : "✗") << " " << cell.figure << " |";
      reproduced[v] += cell.known && cell.reproduced;
    }
    md << "\n";
  }
  md << "| reproduced | |";
  for (int n : reproduced) md << " " << n << " of " << claims.size() << " |";
  md << "\n";
  return md.str();
}

Status RunAblation(const StudyConfig& base, AblationSet set, bool report_only,
                   const std::function<void(const std::string&, const StudyProgress&)>& progress) {
  const std::vector<AblationVariant> variants = AblationVariants(set);
  const StudyConfig base_config = VariantConfig(base, variants.front());
  std::vector<std::string> names, changes;
  std::vector<StudyResults> all;
  for (const AblationVariant& variant : variants) {
    const StudyConfig config = VariantConfig(base, variant);
    if (!report_only) {
      // Runs the change cannot alter are the base's: copy them rather than run them again.
      if (variant.name != variants.front().name) {
        const RunStore from(base_config.out_dir), to(config.out_dir);
        for (const RunSpec& spec : config.runs) {
          if (variant.affects(spec)) continue;
          const int steps = config.simulation.total_steps / spec.agents;
          for (int m = 0; m < config.maps; ++m) {
            if (to.Has(spec.Key(), m, steps) || !from.Has(spec.Key(), m, steps)) continue;
            std::error_code ec;
            fs::create_directories(fs::path(to.PathFor(spec.Key(), m)).parent_path(), ec);
            fs::copy_file(from.PathFor(spec.Key(), m), to.PathFor(spec.Key(), m),
                          fs::copy_options::overwrite_existing, ec);
            if (ec) return Status::Unavailable("cannot copy " + from.PathFor(spec.Key(), m));
          }
        }
      }
      StatusOr<StudySummary> summary = RunStudy(config, [&](const StudyProgress& p) {
        if (progress) progress(variant.name, p);
      });
      if (!summary.ok()) return summary.status().WithContext("ablation " + variant.name);
    }
    StatusOr<StudyResults> results = LoadResults(config);
    if (!results.ok()) return results.status();
    BIONIC_RETURN_IF_ERROR(WriteReport(*results, 0.0));
    names.push_back(variant.name);
    changes.push_back(variant.change);
    all.push_back(std::move(results).value());
  }
  return WriteFileAtomically((fs::path(base.out_dir) / "claims.md").string(),
                             ClaimsMarkdown(names, changes, all));
}

}  // namespace bionic::study
