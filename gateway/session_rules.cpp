#include "gateway/session_rules.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>

#include "core/geo.h"
#include "gateway/validation.h"
#include "geostat/variogram_model.h"
#include "search/goal_weight.h"
#include "search/planner.h"
#include "search/strategy.h"

namespace bionic::gateway {

StatusOr<CheckedSessionRequest> CheckSessionRequest(const api::CreateSessionRequest& request,
                                                    const SessionRequestRules& rules) {
  api::CreateSessionRequest r = request;
  if (!r.name().empty()) BIONIC_RETURN_IF_ERROR(CheckText(r.name(), "name", 64));
  if (r.variable().empty()) r.set_variable("vwc");
  BIONIC_RETURN_IF_ERROR(CheckId(r.variable(), "variable", 32));
  if (r.unit().empty() && r.variable() == "vwc") r.set_unit("m3/m3");
  if (!r.unit().empty()) BIONIC_RETURN_IF_ERROR(CheckText(r.unit(), "unit", 16));
  if (r.value_min() == 0.0 && r.value_max() == 0.0) r.set_value_max(0.7);
  if (!std::isfinite(r.value_min()) || !std::isfinite(r.value_max()) ||
      !(r.value_min() < r.value_max())) {
    return Status::InvalidArgument("valueMin must be below valueMax");
  }
  if (r.strategy().empty()) r.set_strategy(search::kDefaultStrategy);
  BIONIC_RETURN_IF_ERROR(search::LookUpStrategy(r.strategy()).status());
  if (r.variogram_model().empty()) r.set_variogram_model("spherical");
  BIONIC_RETURN_IF_ERROR(geostat::ParseModelType(r.variogram_model()).status());
  if (r.start_team_size() == 0) r.set_start_team_size(session::kDefaultStartTeamSize);
  BIONIC_RETURN_IF_ERROR(session::CheckStart(
      r.start(), static_cast<int>(std::min<uint32_t>(r.start_team_size(), 1u << 20)), "start"));
  if (r.max_gps_accuracy_m() == 0.0) r.set_max_gps_accuracy_m(25.0);
  if (!(r.max_gps_accuracy_m() > 0.0 && r.max_gps_accuracy_m() <= 1000.0)) {
    return Status::InvalidArgument("maxGpsAccuracyM must be in (0, 1000] metres");
  }
  // The grid: fixed now, or centred on the first agent.
  const bool fixed = r.has_grid() && r.grid().width_cells() > 0;
  const double cell = fixed ? r.grid().cell_size_m() : r.cell_size_m();
  const uint32_t width = fixed ? r.grid().width_cells() : r.width_cells();
  const uint32_t height = fixed ? r.grid().height_cells() : r.height_cells();
  if (!fixed && !r.centre_on_first_agent()) {
    return Status::InvalidArgument(
        "give a grid, or centreOnFirstAgent with cellSizeM, "
        "widthCells and heightCells");
  }
  if (!(cell >= 0.5 && cell <= 1000.0)) {
    return Status::InvalidArgument("the cell size must be between 0.5 and 1000 metres");
  }
  if (width < 2 || height < 2 || width > 1000 || height > 1000) {
    return Status::InvalidArgument("the grid must have 2 to 1000 cells on each side");
  }
  if (static_cast<int64_t>(width) * height > rules.max_grid_cells) {
    return Status::InvalidArgument("the grid may have at most " +
                                   std::to_string(rules.max_grid_cells) +
                                   " cells (width × height)");
  }
  if (fixed && !ValidLatLon(r.grid().origin_lat_deg(), r.grid().origin_lon_deg())) {
    return Status::InvalidArgument("grid.originLatDeg/originLonDeg must be a WGS84 position");
  }
  for (const api::Cell& c : r.obstacles()) {
    if (c.col() < 0 || c.row() < 0 || c.col() >= static_cast<int>(width) ||
        c.row() >= static_cast<int>(height)) {
      return Status::InvalidArgument("obstacle cell (" + std::to_string(c.col()) + ", " +
                                     std::to_string(c.row()) + ") is outside the grid");
    }
  }
  if (static_cast<size_t>(r.obstacles_size()) >= static_cast<size_t>(width) * height) {
    return Status::InvalidArgument("obstacles cover the whole grid");
  }
  if (!r.has_grid()) {
    r.mutable_grid()->set_cell_size_m(cell);
    r.mutable_grid()->set_width_cells(width);
    r.mutable_grid()->set_height_cells(height);
  }
  return CheckedSessionRequest{r, fixed};
}

StatusOr<msg::SessionConfig> MakeGridConfig(const std::string& session_id, int64_t created_ms,
                                            const api::CreateSessionRequest& request,
                                            double lat_deg, double lon_deg, bool centred) {
  const api::CreateSessionRequest& r = request;
  const double cell = r.grid().cell_size_m();
  const int w = static_cast<int>(r.grid().width_cells()),
            h = static_cast<int>(r.grid().height_cells());
  LatLon origin{lat_deg, lon_deg};
  if (centred) {
    // The first agent stands at the centre: the origin is half the grid south-west of it.
    origin = LocalFrame(lat_deg, lon_deg).ToWgs84(-0.5 * w * cell, -0.5 * h * cell);
  }
  session::SessionSpec spec;
  spec.session_id = session_id;
  spec.revision = 1;
  spec.origin_lat_deg = origin.lat_deg;
  spec.origin_lon_deg = origin.lon_deg;
  spec.grid.width = w;
  spec.grid.height = h;
  spec.grid.cell_size_m = cell;
  spec.obstacles = fields::ObstacleMask::None(w, h);
  for (const api::Cell& c : r.obstacles()) {
    spec.obstacles.blocked[static_cast<size_t>(c.row()) * w + c.col()] = 1;
  }
  spec.strategy = r.strategy();
  if (r.has_weights()) {
    const api::Weights& wt = r.weights();
    spec.weights = {wt.expected_value(),   wt.uncertainty(),         wt.prefer_center(),
                    wt.prefer_closeness(), wt.prefer_current_goal(), wt.step_cost()};
  } else {
    spec.weights = search::GoalWeightRule{}.Weights(1);
    spec.auto_goal_weight = true;
  }
  spec.value_min = r.value_min();
  spec.value_max = r.value_max();
  spec.reading_budget = r.reading_budget();
  spec.variogram_model = *geostat::ParseModelType(r.variogram_model());
  spec.start = r.start();
  spec.start_team_size = static_cast<int>(r.start_team_size());
  msg::SessionConfig config = session::ConfigFromSpec(spec);
  config.name(r.name());
  config.variable(r.variable());
  config.unit(r.unit());
  config.created_unix_ms(created_ms);
  auto checked = session::SpecFromConfig(config);
  if (!checked.ok()) return checked.status();
  return config;
}

Status BelowBound(size_t used, int max, Status (*refuse)(std::string), const std::string& what) {
  if (used < static_cast<size_t>(max)) return Status::Ok();
  return refuse(what + " (" + std::to_string(max) + ")");
}

int64_t TakenOnGatewayClock(const api::MeasurementRequest& r, int64_t now_ms) {
  if (r.sent_unix_ms() == 0) return r.taken_unix_ms();
  return r.taken_unix_ms() - (r.sent_unix_ms() - now_ms);
}

Status CheckReadingRequest(const api::MeasurementRequest& r, int64_t now_ms,
                           const ReadingRules& rules) {
  BIONIC_RETURN_IF_ERROR(CheckId(r.reading_id(), "readingId", kMaxReadingIdLength));
  BIONIC_RETURN_IF_ERROR(CheckFix(r.fix()));
  if (r.sent_unix_ms() != 0) {
    if (r.taken_unix_ms() <= 0) {
      return Status::InvalidArgument("takenUnixMs is required (Unix milliseconds)");
    }
    if (r.sent_unix_ms() < now_ms - kMaxPhoneClockOffsetMs ||
        r.sent_unix_ms() > now_ms + kMaxPhoneClockOffsetMs) {
      return Status::InvalidArgument(
          "sentUnixMs is more than a year from the laptop's clock; set the phone's date");
    }
  }
  BIONIC_RETURN_IF_ERROR(CheckTimestamp(TakenOnGatewayClock(r, now_ms), now_ms, rules.max_age_ms,
                                        rules.max_ahead_ms, "takenUnixMs"));
  if (!std::isfinite(r.value())) return Status::InvalidArgument("value must be a finite number");
  BIONIC_RETURN_IF_ERROR(CheckSensor(r.sensor()));
  if (!r.source().empty() && r.source() != "ble" && r.source() != "manual") {
    return Status::InvalidArgument("source must be \"ble\" or \"manual\"");
  }
  return Status::Ok();
}

Status CheckAccuracy(const api::Fix& fix, double max_accuracy_m) {
  if (fix.accuracy_m() <= max_accuracy_m) return Status::Ok();
  char buffer[160];
  std::snprintf(buffer, sizeof buffer,
                "GPS accuracy %.1f m is worse than this session allows (%.1f m); wait for a "
                "better fix",
                fix.accuracy_m(), max_accuracy_m);
  return Status::OutOfRange(buffer);
}

Status RejectionStatus(session::Rejection rejection, const session::SessionSpec& spec,
                       const std::string& unit) {
  switch (rejection) {
    case session::Rejection::kNone:
      return Status::Ok();
    case session::Rejection::kOutsideGrid:
      return Status::OutOfRange("the position is outside the session's field");
    case session::Rejection::kInObstacle:
      return Status::OutOfRange("the position is in an obstacle cell");
    case session::Rejection::kOutOfRange: {
      char buffer[128];
      std::snprintf(buffer, sizeof buffer, "value must be between %g and %g %s", spec.value_min,
                    spec.value_max, unit.c_str());
      return Status::OutOfRange(buffer);
    }
    default:
      return Status::InvalidArgument(session::RejectionName(rejection));
  }
}

}  // namespace bionic::gateway
