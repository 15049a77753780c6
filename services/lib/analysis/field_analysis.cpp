#include "analysis/field_analysis.h"

#include <algorithm>
#include <filesystem>
#include <map>
#include <memory>
#include <sstream>

#include "core/atomic_file.h"
#include "core/options_check.h"
#include "core/png_image.h"
#include "geostat/empirical_variogram.h"
#include "geostat/live_kriging.h"
#include "geostat/variogram_fit.h"
#include "metrics/map_metrics.h"
#include "session/session_spec.h"
#include "store/session_store.h"
#include "study/study_report.h"
#include "study/svg_plot.h"

namespace bionic::analysis {

namespace fs = std::filesystem;

namespace {

struct SessionReadings {
  std::string id;
  std::vector<geostat::Reading> readings;  // in the reference frame, in recorded order
  std::string start;                       // the start rule the session recorded ("" if none)
};

// Ordinary Kriging of `readings` on `grid` with a variogram fitted to them.
StatusOr<std::unique_ptr<geostat::OrdinaryKriging>> KrigeTruth(
    const GridSpec& grid, geostat::ModelType model, const std::vector<geostat::Reading>& readings,
    geostat::VariogramFitSummary* fit) {
  geostat::EmpiricalVariogram empirical(
      geostat::EmpiricalVariogramOptions::ForDomain(grid.DiagonalM()));
  for (const geostat::Reading& r : readings) empirical.Add(r.x_m, r.y_m, r.value);
  geostat::VariogramFitOptions fit_options;
  fit_options.model = model;
  *fit = geostat::FitVariogram(empirical, fit_options);
  return geostat::OrdinaryKriging::Create(grid, fit->model, readings, {});
}

Status WriteMap(const fs::path& base, const GridSpec& grid, const std::vector<double>& map,
                double lo, double hi) {
  std::ostringstream csv;
  csv << "x_m,y_m,estimate\n";
  for (size_t g = 0; g < grid.cells(); ++g) {
    csv << grid.CentreX(grid.ColOf(g)) << ',' << grid.CentreY(grid.RowOf(g)) << ',' << map[g]
        << '\n';
  }
  BIONIC_RETURN_IF_ERROR(WriteFileAtomically(base.string() + ".csv", csv.str()));
  auto png = EncodeMapPng(map, grid.width, grid.height, lo, hi, std::max(1, 400 / grid.width));
  if (!png.ok()) return png.status();
  return WriteFileAtomically(base.string() + ".png", *png);
}

using study::Fixed;

// A session's start label: the one given, else the rule it recorded ("users": users' choice).
std::string StartLabel(const std::map<std::string, std::string>& given, const SessionReadings& s) {
  const auto label = given.find(s.id);
  if (label != given.end()) return label->second;
  if (s.start == "users") return "users' choice";
  return s.start.empty() ? "-" : s.start;
}

// The last readings' scores averaged over the sessions of each start label: the paper's
// comparison of field variants (centre, edges, users' choice, wandering).
std::string ByStartTable(const std::map<std::string, std::vector<metrics::MapScore>>& by_start) {
  std::ostringstream md;
  md << "\n## By start\n\nMean over the sessions of each start, at their last reading.\n\n"
        "| start | sessions | CA50 | CA75 | CA90 | CA95 | CA99 | SSE |\n"
        "|---|---|---|---|---|---|---|---|\n";
  for (const auto& [label, scores] : by_start) {
    metrics::MapScore mean;
    for (const metrics::MapScore& s : scores) {
      for (size_t k = 0; k < mean.ca.size(); ++k) mean.ca[k] += s.ca[k] / scores.size();
      mean.sse += s.sse / scores.size();
    }
    md << "| " << label << " | " << scores.size();
    for (double ca : mean.ca) md << " | " << Fixed(ca, 3);
    md << " | " << Fixed(mean.sse, 4) << " |\n";
  }
  return md.str();
}

}  // namespace

// Every session's readings, in the first session's frame (whose spec is `reference`); those
// off its grid or without a finite value are left out.
struct FieldReadings {
  std::optional<session::SessionSpec> reference;
  std::vector<SessionReadings> sessions;
  std::vector<geostat::Reading> pooled;
};

StatusOr<FieldReadings> LoadSessions(const AnalyzeOptions& options, store::SessionStore& store,
                                     std::ostream& out) {
  FieldReadings field;
  std::optional<session::SessionSpec>& reference = field.reference;
  std::vector<SessionReadings>& sessions = field.sessions;
  std::vector<geostat::Reading>& pooled = field.pooled;
  for (const std::string& id : options.sessions) {
    auto config = store.Session(id);
    if (!config.ok()) return config.status();
    if (!config->has_value()) return Status::NotFound("no session '" + id + "' in the store");
    auto spec = session::SpecFromConfig(**config);
    if (!spec.ok()) return spec.status();
    if (!reference) reference = *spec;
    const LocalFrame frame = reference->frame();
    auto rows = store.Readings(id);
    if (!rows.ok()) return rows.status();
    SessionReadings s{id, {}, spec->start};
    for (const store::ReadingRow& row : *rows) {
      const msg::Measurement& m = row.reading;
      double x, y;
      frame.ToLocal(m.fix().lat_deg(), m.fix().lon_deg(), &x, &y);
      int col, row_index;
      if (!std::isfinite(m.value()) || !reference->grid.CellOf(x, y, &col, &row_index)) continue;
      s.readings.push_back({x, y, m.value()});
      pooled.push_back({x, y, m.value()});
    }
    out << "session " << id << ": " << s.readings.size() << " readings on the reference grid\n";
    sessions.push_back(std::move(s));
  }
  return field;
}

// One session scored reading by reading against its truth: the rows of its CSV, its last
// score, and its map after `map_after` readings (written beside the report).
struct SessionScores {
  std::string csv, truth_used, after_md;
  std::vector<double> xs, ca90, sse;
  metrics::MapScore last;
};

StatusOr<SessionScores> ScoreSession(const AnalyzeOptions& options, const FieldReadings& field,
                                     size_t k, const std::vector<double>& truth_map, double lo,
                                     double hi, const fs::path& dir, std::ostream& out) {
  const std::vector<SessionReadings>& sessions = field.sessions;
  const session::SessionSpec& reference = *field.reference;
  const GridSpec& grid = reference.grid;
  const SessionReadings& s = sessions[k];
  SessionScores scores;
  // This session's truth: from the others (leave-one-out) when they can make one.
  std::vector<geostat::Reading> others;
  for (size_t j = 0; j < sessions.size(); ++j) {
    if (j != k)
      others.insert(others.end(), sessions[j].readings.begin(), sessions[j].readings.end());
  }
  scores.truth_used = "pooled";
  std::unique_ptr<geostat::OrdinaryKriging> own_truth;
  if (options.leave_one_out && others.size() >= 3) {
    geostat::VariogramFitSummary others_fit;
    auto loo = KrigeTruth(grid, reference.variogram_model, others, &others_fit);
    if (!loo.ok()) return loo.status();
    own_truth = std::move(loo).value();
    scores.truth_used = "others (" + std::to_string(others.size()) + ")";
  } else if (options.leave_one_out) {
    out << "session " << s.id << ": too few readings in the other sessions; scored against "
        << "the pooled truth\n";
  }
  const metrics::MapScorer scorer(own_truth ? own_truth->estimate() : truth_map);
  geostat::LiveKrigingOptions live_options;
  live_options.grid = grid;
  live_options.fit.model = reference.variogram_model;
  auto live = geostat::LiveKriging::Create(live_options);
  if (!live.ok()) return live.status();
  std::ostringstream csv;
  std::ostringstream after;
  csv << "reading,ca50,ca75,ca90,ca95,ca99,sse\n";
  std::vector<double>& xs = scores.xs;
  std::vector<double>& ca90_values = scores.ca90;
  std::vector<double>& sse_values = scores.sse;
  metrics::MapScore score;
  double sum = 0.0;
  for (size_t i = 0; i < s.readings.size(); ++i) {
    auto update = (*live)->Add(s.readings[i]);
    if (!update.ok()) return update.status();
    sum += s.readings[i].value;
    if ((*live)->ready()) {
      score = scorer.Score((*live)->estimate());
    } else {
      score = scorer.Score(std::vector<double>(grid.cells(), sum / (i + 1)));
    }
    if (static_cast<int>(i) + 1 ==
        std::min<int>(options.map_after, static_cast<int>(s.readings.size()))) {
      const std::vector<double> map =
          (*live)->ready() ? (*live)->estimate() : std::vector<double>(grid.cells(), sum / (i + 1));
      BIONIC_RETURN_IF_ERROR(WriteMap(dir / (s.id + "_after"), grid, map, lo, hi));
      after << "### " << s.id << " after " << i + 1 << " readings\n\n![" << s.id << "](" << s.id
            << "_after.png)\n\n";
    }
    csv << i + 1;
    for (double ca : score.ca) csv << ',' << ca;
    csv << ',' << score.sse << '\n';
    xs.push_back(static_cast<double>(i + 1));
    ca90_values.push_back(score.ca[2]);
    sse_values.push_back(score.sse);
  }
  scores.csv = csv.str();
  scores.after_md = after.str();
  scores.last = score;
  return scores;
}

Status RunFieldAnalysis(const AnalyzeOptions& options, std::ostream& out) {
  if (std::string error; !options.IsValid(&error)) return Status::InvalidArgument(error);
  if (options.sessions.empty()) return Status::InvalidArgument("--sessions lists no session");
  if (options.out_dir.empty()) return Status::InvalidArgument("--out is required");
  auto store = store::SessionStore::Open(options.store_path, /*read_only=*/true);
  if (!store.ok()) return store.status();

  StatusOr<FieldReadings> field = LoadSessions(options, *store, out);
  if (!field.ok()) return field.status();
  const std::optional<session::SessionSpec>& reference = field->reference;
  const std::vector<SessionReadings>& sessions = field->sessions;
  const std::vector<geostat::Reading>& pooled = field->pooled;
  if (pooled.size() < 3) return Status::FailedPrecondition("fewer than 3 readings in all");

  // The pooled ground truth: one fit on everything, then Ordinary Kriging.
  const GridSpec grid = reference->grid;
  geostat::VariogramFitSummary fit;
  auto truth = KrigeTruth(grid, reference->variogram_model, pooled, &fit);
  if (!truth.ok()) return truth.status();
  const std::vector<double>& truth_map = (*truth)->estimate();
  out << "ground truth: " << pooled.size() << " pooled readings, " << fit.model.ToString()
      << (fit.fitted ? "" : " (" + fit.message + ")") << "\n";
  const auto [truth_lo, truth_hi] = std::minmax_element(truth_map.begin(), truth_map.end());
  const double lo = *truth_lo, hi = *truth_hi;

  std::error_code ec;
  fs::create_directories(options.out_dir, ec);
  if (ec) return Status::Unavailable("cannot create " + options.out_dir);
  const fs::path dir(options.out_dir);
  {
    std::ostringstream csv;
    csv << "x_m,y_m,truth,variance\n";
    for (size_t g = 0; g < grid.cells(); ++g) {
      csv << grid.CentreX(grid.ColOf(g)) << ',' << grid.CentreY(grid.RowOf(g)) << ','
          << truth_map[g] << ',' << (*truth)->variance()[g] << '\n';
    }
    BIONIC_RETURN_IF_ERROR(WriteFileAtomically((dir / "ground_truth.csv").string(), csv.str()));
    auto png =
        EncodeMapPng(truth_map, grid.width, grid.height, lo, hi, std::max(1, 400 / grid.width));
    if (!png.ok()) return png.status();
    BIONIC_RETURN_IF_ERROR(WriteFileAtomically((dir / "ground_truth.png").string(), *png));
  }

  // Each session, reading by reading.
  const char* truth_name = options.leave_one_out ? "leave-one-out" : "pooled";
  study::SvgChart ca90(std::string("CA90 against the ") + truth_name + " ground truth",
                       "reading number", "CA90");
  ca90.SetYRange(0.0, 1.05);
  study::SvgChart sse(std::string("SSE against the ") + truth_name + " ground truth",
                      "reading number", "SSE");
  std::map<std::string, std::string> starts(options.starts.begin(), options.starts.end());
  std::map<std::string, std::vector<metrics::MapScore>> by_start;
  std::ostringstream report, after;
  report << "# Field analysis\n\nPooled ground truth: Ordinary Kriging of " << pooled.size()
         << " readings of " << sessions.size() << " sessions with " << fit.model.ToString()
         << ".\n\nEach session is scored against "
         << (options.leave_one_out
                 ? "a truth kriged from the other sessions' readings (leave-one-out)"
                 : "the pooled truth, its own readings included")
         << ". Last reading:\n\n| session | start | cell | truth | readings | CA50 | CA75 | CA90 | "
            "CA95 | CA99 | SSE |\n|---|---|---|---|---|---|---|---|---|---|---|\n";
  after << "\n## Maps after " << options.map_after << " readings\n\n";
  for (size_t k = 0; k < sessions.size(); ++k) {
    const SessionReadings& s = sessions[k];
    StatusOr<SessionScores> scored = ScoreSession(options, *field, k, truth_map, lo, hi, dir, out);
    if (!scored.ok()) return scored.status();
    const std::vector<double>& xs = scored->xs;
    const metrics::MapScore& score = scored->last;
    after << scored->after_md;
    BIONIC_RETURN_IF_ERROR(WriteFileAtomically((dir / (s.id + ".csv")).string(), scored->csv));
    const std::string label = StartLabel(starts, s);
    ca90.Line(xs, scored->ca90, study::SeriesColour(k), s.id + " (" + label + ")");
    sse.Line(xs, scored->sse, study::SeriesColour(k), s.id + " (" + label + ")");
    by_start[label].push_back(score);
    report << "| " << s.id << " | " << label << " | " << Fixed(grid.cell_size_m, 1) << " m | "
           << scored->truth_used << " | " << s.readings.size();
    for (double ca : score.ca) report << " | " << Fixed(ca, 3);
    report << " | " << Fixed(score.sse, 4) << " |\n";
  }
  BIONIC_RETURN_IF_ERROR(WriteFileAtomically((dir / "ca90.svg").string(), ca90.Render()));
  BIONIC_RETURN_IF_ERROR(WriteFileAtomically((dir / "sse.svg").string(), sse.Render()));
  report << ByStartTable(by_start);
  report << "\n![CA90](ca90.svg) ![SSE](sse.svg)\n\n![ground truth](ground_truth.png)\n"
         << after.str();
  BIONIC_RETURN_IF_ERROR(WriteFileAtomically((dir / "report.md").string(), report.str()));
  out << "wrote " << options.out_dir << "/report.md\n";
  return Status::Ok();
}

bool AnalyzeOptions::IsValid(std::string* error) const {
  return OptionsCheck("AnalyzeOptions", error)
      .NonEmpty("store_path", store_path)
      .That(!sessions.empty(), "sessions", "must name at least one session")
      .NonEmpty("out_dir", out_dir)
      .AtLeast("map_after", map_after, 3)
      .ok();
}

}  // namespace bionic::analysis
