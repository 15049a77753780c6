#include "dds/json_codec.h"

#include "dds/strategy_field.h"

#include <cmath>

namespace bionic::dds {
namespace {

// JSON has no NaN: absent channels become null.
nlohmann::json Number(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); }

nlohmann::json Fix(const msg::GeoFix& f) {
  return {{"lat_deg", Number(f.lat_deg())},
          {"lon_deg", Number(f.lon_deg())},
          {"accuracy_m", Number(f.accuracy_m())}};
}

nlohmann::json Position(const msg::GridPosition& p) {
  return {{"east_m", Number(p.east_m())},
          {"north_m", Number(p.north_m())},
          {"col", p.col()},
          {"row", p.row()}};
}

nlohmann::json CellJson(const msg::GridCell& c) { return {{"col", c.col()}, {"row", c.row()}}; }

}  // namespace

nlohmann::json ToJson(const msg::SessionConfig& m) {
  const msg::SbsWeights& w = m.weights();
  size_t blocked = 0;
  for (uint8_t b : m.obstacles()) blocked += b != 0;
  return {{"session_id", m.session_id()},
          {"revision", m.revision()},
          {"name", m.name()},
          {"created_unix_ms", m.created_unix_ms()},
          {"active", m.active()},
          {"origin_lat_deg", m.origin_lat_deg()},
          {"origin_lon_deg", m.origin_lon_deg()},
          {"origin_height_m", Number(m.origin_height_m())},
          {"cell_size_m", m.cell_size_m()},
          {"width_cells", m.width_cells()},
          {"height_cells", m.height_cells()},
          {"variable", m.variable()},
          {"unit", m.unit()},
          {"value_min", m.value_min()},
          {"value_max", m.value_max()},
          {"strategy", StrategyOf(m)},
          {"weights",
           {{"expected_value", w.expected_value()},
            {"uncertainty", w.uncertainty()},
            {"prefer_center", w.prefer_center()},
            {"prefer_closeness", w.prefer_closeness()},
            {"prefer_current_goal", w.prefer_current_goal()},
            {"step_cost", w.step_cost()}}},
          {"reading_budget", m.reading_budget()},
          {"obstacle_cells", blocked},
          {"variogram_model", m.variogram_model()},
          {"start", m.start()},
          {"start_team_size", m.start_team_size()}};
}

nlohmann::json ToJson(const msg::Measurement& m) {
  return {{"session_id", m.session_id()},
          {"measurement_id", m.measurement_id()},
          {"agent_id", m.agent_id()},
          {"agent_seq", m.agent_seq()},
          {"taken_unix_ms", m.taken_unix_ms()},
          {"phone_taken_unix_ms", m.phone_taken_unix_ms()},
          {"published_unix_ms", m.published_unix_ms()},
          {"fix", Fix(m.fix())},
          {"position", Position(m.position())},
          {"value", Number(m.value())},
          {"vwc_m3m3", Number(m.vwc_m3m3())},
          {"temperature_c", Number(m.temperature_c())},
          {"ec_us_cm", Number(m.ec_us_cm())},
          {"sensor_id", m.sensor_id()},
          {"source", m.source()}};
}

nlohmann::json ToJson(const msg::AgentState& m) {
  return {{"session_id", m.session_id()},
          {"agent_id", m.agent_id()},
          {"stamp_unix_ms", m.stamp_unix_ms()},
          {"display_name", m.display_name()},
          {"status", m.status() == msg::AGENT_ACTIVE ? "active" : "left"},
          {"fix", Fix(m.fix())},
          {"position", Position(m.position())},
          {"heading_deg", Number(m.heading_deg())},
          {"readings", m.readings()},
          {"source", m.source()}};
}

nlohmann::json ToJson(const msg::MapEstimate& m, bool with_layers) {
  nlohmann::json triggers = nlohmann::json::array();
  for (const msg::MapTrigger& t : m.triggers()) {
    triggers.push_back({{"agent_id", t.agent_id()},
                        {"measurement_id", t.measurement_id()},
                        {"agent_seq", t.agent_seq()},
                        {"col", t.col()},
                        {"row", t.row()},
                        {"east_m", t.east_m()},
                        {"north_m", t.north_m()}});
  }
  nlohmann::json j = {{"session_id", m.session_id()},
                      {"version", m.version()},
                      {"measurement_count", m.measurement_count()},
                      {"distinct_locations", m.distinct_locations()},
                      {"triggers", triggers},
                      {"computed_unix_ms", m.computed_unix_ms()},
                      {"width_cells", m.width_cells()},
                      {"height_cells", m.height_cells()},
                      {"cell_size_m", m.cell_size_m()},
                      {"provisional", m.provisional()},
                      {"variogram",
                       {{"model", m.variogram().model()},
                        {"nugget", m.variogram().nugget()},
                        {"psill", m.variogram().psill()},
                        {"range_m", m.variogram().range_m()},
                        {"shape", m.variogram().shape()}}},
                      {"variogram_fitted", m.variogram_fitted()},
                      {"variogram_converged", m.variogram_converged()},
                      {"producer", m.producer()}};
  if (with_layers) {
    j["estimate"] = m.estimate();
    j["variance"] = m.variance();
  }
  return j;
}

nlohmann::json ToJson(const msg::GoalAssignment& m) {
  nlohmann::json route = nlohmann::json::array();
  for (const msg::GridCell& c : m.route()) route.push_back(CellJson(c));
  return {{"session_id", m.session_id()},
          {"agent_id", m.agent_id()},
          {"seq", m.seq()},
          {"map_version", m.map_version()},
          {"for_measurement_id", m.for_measurement_id()},
          {"issued_unix_ms", m.issued_unix_ms()},
          {"strategy", StrategyOf(m)},
          {"waypoint", CellJson(m.waypoint())},
          {"waypoint_lat_deg", m.waypoint_lat_deg()},
          {"waypoint_lon_deg", m.waypoint_lon_deg()},
          {"goal", CellJson(m.goal())},
          {"goal_lat_deg", m.goal_lat_deg()},
          {"goal_lon_deg", m.goal_lon_deg()},
          {"route", route},
          {"finished", m.finished()},
          {"start_spot", m.start_spot()}};
}

nlohmann::json ToJson(const msg::ServiceStatus& m) {
  nlohmann::json counters = nlohmann::json::object();
  for (const msg::Counter& c : m.counters()) counters[c.name()] = c.value();
  nlohmann::json claims = nlohmann::json::array();
  for (const msg::SessionClaim& c : m.claims()) {
    claims.push_back({{"session_id", c.session_id()},
                      {"owned", c.owned()},
                      {"map_version", c.map_version()},
                      {"measurement_count", c.measurement_count()}});
  }
  return {{"service_id", m.service_id()},
          {"kind", m.kind()},
          {"stamp_unix_ms", m.stamp_unix_ms()},
          {"sessions", m.sessions()},
          {"counters", counters},
          {"detail", m.detail()},
          {"claims", claims}};
}

}  // namespace bionic::dds
