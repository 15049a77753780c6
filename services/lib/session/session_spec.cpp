#include "session/session_spec.h"

#include <cmath>

#include "dds/strategy_field.h"
#include "search/goal_weight.h"
#include "search/strategy.h"

namespace bionic::session {

search::SbsWeights SessionSpec::WeightsFor(int live_agents) const {
  search::SbsWeights w = weights;
  // The live planner keys the sweep's table by the agents that take part now.
  if (auto_goal_weight) w.prefer_current_goal = search::GoalWeightRule{}.For(live_agents);
  return w;
}

std::optional<search::StartRule> SessionSpec::StartSpots() const {
  if (start.empty() || start == "users") return std::nullopt;
  StatusOr<search::StartRule> rule = search::StartRule::Parse(start);
  if (!rule.ok()) return std::nullopt;  // SpecFromConfig refused it
  return *rule;
}

Status CheckStart(const std::string& start, int team_size, const std::string& field) {
  if (start.empty() || start == "users") return Status::Ok();
  StatusOr<search::StartRule> rule = search::StartRule::Parse(start);
  if (start.size() > kMaxIdLength || !rule.ok() || rule->kind == search::StartKind::kFile) {
    return Status::InvalidArgument(field +
                                   " must be empty, users, centre, edges, random, spread, ring or "
                                   "ring:R (R in cells), not '" +
                                   start + "'");
  }
  if (team_size < 1 || team_size > kMaxStartTeamSize) {
    return Status::InvalidArgument(field + " lays out spots for 1 to " +
                                   std::to_string(kMaxStartTeamSize) + " people");
  }
  return Status::Ok();
}

LatLon SessionSpec::CellCentre(int col, int row) const {
  return frame().ToWgs84(grid.CentreX(col), grid.CentreY(row));
}

StatusOr<SessionSpec> SpecFromConfig(const msg::SessionConfig& c) {
  SessionSpec s;
  if (c.session_id().empty() || c.session_id().size() > kMaxIdLength) {
    return Status::InvalidArgument("session_id must have 1 to " + std::to_string(kMaxIdLength) +
                                   " characters");
  }
  s.session_id = c.session_id();
  s.revision = c.revision();
  s.active = c.active();
  if (!ValidLatLon(c.origin_lat_deg(), c.origin_lon_deg())) {
    return Status::InvalidArgument("origin must be a WGS84 latitude and longitude");
  }
  s.origin_lat_deg = c.origin_lat_deg();
  s.origin_lon_deg = c.origin_lon_deg();
  s.origin_height_m = std::isfinite(c.origin_height_m()) ? c.origin_height_m() : 0.0;
  if (!(c.cell_size_m() >= 0.1 && c.cell_size_m() <= 1000.0)) {
    return Status::InvalidArgument("cell_size_m must be between 0.1 and 1000 metres");
  }
  if (c.width_cells() < 2 || c.height_cells() < 2 || c.width_cells() > kMaxGridCells ||
      c.height_cells() > kMaxGridCells) {
    return Status::InvalidArgument("the grid must be 2 to " + std::to_string(kMaxGridCells) +
                                   " cells on each side");
  }
  s.grid.cell_size_m = c.cell_size_m();
  s.grid.width = static_cast<int>(c.width_cells());
  s.grid.height = static_cast<int>(c.height_cells());
  s.obstacles = fields::ObstacleMask::None(s.grid.width, s.grid.height);
  if (!c.obstacles().empty()) {
    if (c.obstacles().size() != s.grid.cells()) {
      return Status::InvalidArgument("obstacles must hold one byte per cell (" +
                                     std::to_string(s.grid.cells()) + ")");
    }
    for (size_t g = 0; g < s.grid.cells(); ++g) s.obstacles.blocked[g] = c.obstacles()[g] != 0;
    if (s.obstacles.BlockedCount() == s.grid.cells()) {
      return Status::InvalidArgument("obstacles block every cell");
    }
  }
  StatusOr<const search::StrategyInfo*> strategy = search::LookUpStrategy(dds::StrategyOf(c));
  if (!strategy.ok()) return strategy.status();
  s.strategy = (*strategy)->name;
  const msg::SbsWeights& w = c.weights();
  s.weights = {w.expected_value(),   w.uncertainty(),         w.prefer_center(),
               w.prefer_closeness(), w.prefer_current_goal(), w.step_cost()};
  s.auto_goal_weight = w.prefer_current_goal() < 0.0;
  if (s.auto_goal_weight) s.weights.prefer_current_goal = 0.0;
  std::string error;
  if (!s.weights.IsValid(&error)) return Status::InvalidArgument(error);
  if (!std::isfinite(c.value_min()) || !std::isfinite(c.value_max()) ||
      !(c.value_min() < c.value_max())) {
    return Status::InvalidArgument("value_min must be finite and below value_max");
  }
  s.value_min = c.value_min();
  s.value_max = c.value_max();
  s.reading_budget = c.reading_budget();
  const std::string model = c.variogram_model().empty() ? "spherical" : c.variogram_model();
  StatusOr<geostat::ModelType> type = geostat::ParseModelType(model);
  if (!type.ok()) return type.status();
  s.variogram_model = *type;
  s.start_team_size =
      c.start_team_size() == 0 ? kDefaultStartTeamSize : static_cast<int>(c.start_team_size());
  BIONIC_RETURN_IF_ERROR(CheckStart(c.start(), s.start_team_size, "start"));
  s.start = c.start();
  return s;
}

msg::SessionConfig ConfigFromSpec(const SessionSpec& s) {
  msg::SessionConfig c;
  c.session_id(s.session_id);
  c.revision(s.revision);
  c.active(s.active);
  c.origin_lat_deg(s.origin_lat_deg);
  c.origin_lon_deg(s.origin_lon_deg);
  c.origin_height_m(s.origin_height_m);
  c.cell_size_m(s.grid.cell_size_m);
  c.width_cells(static_cast<uint32_t>(s.grid.width));
  c.height_cells(static_cast<uint32_t>(s.grid.height));
  c.value_min(s.value_min);
  c.value_max(s.value_max);
  dds::SetStrategy(s.strategy, &c);
  msg::SbsWeights w;
  w.expected_value(s.weights.expected_value);
  w.uncertainty(s.weights.uncertainty);
  w.prefer_center(s.weights.prefer_center);
  w.prefer_closeness(s.weights.prefer_closeness);
  w.prefer_current_goal(s.auto_goal_weight ? -1.0 : s.weights.prefer_current_goal);
  w.step_cost(s.weights.step_cost);
  c.weights(w);
  c.reading_budget(s.reading_budget);
  c.variogram_model(geostat::ModelName(s.variogram_model));
  c.start(s.start);
  c.start_team_size(static_cast<uint32_t>(s.start_team_size));
  if (s.obstacles.BlockedCount() > 0) {
    std::vector<uint8_t> bytes(s.obstacles.blocked.begin(), s.obstacles.blocked.end());
    c.obstacles(bytes);
  }
  return c;
}

const char* RejectionName(Rejection r) {
  switch (r) {
    case Rejection::kNone:
      return "accepted";
    case Rejection::kMalformed:
      return "rejected_malformed";
    case Rejection::kNotFinite:
      return "rejected_not_finite";
    case Rejection::kOutsideGrid:
      return "rejected_outside_grid";
    case Rejection::kInObstacle:
      return "rejected_in_obstacle";
    case Rejection::kOutOfRange:
      return "rejected_out_of_range";
    case Rejection::kInactiveSession:
      return "rejected_inactive_session";
  }
  return "rejected";
}

Rejection CheckReading(const SessionSpec& spec, const msg::Measurement& m, int* col, int* row) {
  if (m.measurement_id().empty() || m.measurement_id().size() > kMaxMeasurementIdLength ||
      m.agent_id().empty() || m.agent_id().size() > kMaxIdLength) {
    return Rejection::kMalformed;
  }
  if (!std::isfinite(m.value()) || !std::isfinite(m.position().east_m()) ||
      !std::isfinite(m.position().north_m())) {
    return Rejection::kNotFinite;
  }
  if (!spec.active) return Rejection::kInactiveSession;
  if (!spec.grid.CellOf(m.position().east_m(), m.position().north_m(), col, row)) {
    return Rejection::kOutsideGrid;
  }
  if (spec.obstacles.Blocked(*col, *row)) return Rejection::kInObstacle;
  if (m.value() < spec.value_min || m.value() > spec.value_max) return Rejection::kOutOfRange;
  return Rejection::kNone;
}

uint32_t ShardOf(const std::string& session_id, uint32_t count) {
  uint32_t hash = 2166136261u;
  for (unsigned char c : session_id) {
    hash ^= c;
    hash *= 16777619u;
  }
  return count == 0 ? 0 : hash % count;
}

}  // namespace bionic::session
