#include "gateway/api_views.h"

#include <google/protobuf/util/json_util.h>

#include <cmath>
#include <set>
#include <utility>

#include "dds/json_codec.h"
#include "dds/strategy_field.h"
#include "gateway/progress.h"
#include "gateway/session_rules.h"
#include "search/strategy.h"

namespace bionic::gateway {

std::string ToApiJson(const google::protobuf::Message& message) {
  google::protobuf::util::JsonPrintOptions options;
  options.always_print_primitive_fields = true;
  std::string out;
  // Printing fails only for a message that cannot be built from its descriptor, never here.
  (void)google::protobuf::util::MessageToJsonString(message, &out, options);
  return out;
}

Status FromApiJson(const std::string& body, google::protobuf::Message* message) {
  google::protobuf::util::JsonParseOptions options;
  options.ignore_unknown_fields = false;
  const auto status = google::protobuf::util::JsonStringToMessage(body, message, options);
  if (!status.ok()) {
    return Status::InvalidArgument("the body is not a valid " + message->GetDescriptor()->name() +
                                   ": " + std::string(status.message()));
  }
  return Status::Ok();
}

api::Cell CellOf(int col, int row) {
  api::Cell c;
  c.set_col(col);
  c.set_row(row);
  return c;
}

std::string ReadingIdOf(const std::string& measurement_id, const std::string& agent_id) {
  const std::string prefix = agent_id + ":";
  return measurement_id.compare(0, prefix.size(), prefix) == 0
             ? measurement_id.substr(prefix.size())
             : measurement_id;
}

std::string JoinUrlOf(const std::string& base, const std::string& session_id,
                      const std::string& join_token) {
  return base + "/app/#s=" + session_id + "&t=" + join_token;
}

api::StrategyList StrategyListView() {
  api::StrategyList list;
  for (const search::StrategyInfo* info : search::Strategies()) {
    api::Strategy* s = list.add_strategies();
    s->set_name(info->name);
    s->set_label(info->label);
    s->set_summary(info->summary);
    s->set_uses_map(info->uses_map);
    s->set_single_agent(info->single_agent);
    s->set_external(info->external);
  }
  list.set_default_strategy(search::kDefaultStrategy);
  return list;
}

api::Goal GoalView(const msg::GoalAssignment& g) {
  api::Goal v;
  v.set_seq(g.seq());
  v.set_map_version(g.map_version());
  *v.mutable_waypoint() = CellOf(g.waypoint().col(), g.waypoint().row());
  v.set_waypoint_lat_deg(g.waypoint_lat_deg());
  v.set_waypoint_lon_deg(g.waypoint_lon_deg());
  *v.mutable_goal() = CellOf(g.goal().col(), g.goal().row());
  v.set_goal_lat_deg(g.goal_lat_deg());
  v.set_goal_lon_deg(g.goal_lon_deg());
  for (const msg::GridCell& c : g.route()) *v.add_route() = CellOf(c.col(), c.row());
  v.set_finished(g.finished());
  v.set_strategy(dds::StrategyOf(g));
  v.set_issued_unix_ms(g.issued_unix_ms());
  v.set_for_reading_id(ReadingIdOf(g.for_measurement_id(), g.agent_id()));
  v.set_start_spot(g.start_spot());
  return v;
}

api::Session SessionView(const SessionRecord& s, bool admin, const std::string& base) {
  api::Session v;
  v.set_session_id(s.id);
  v.set_name(s.request.name());
  v.set_variable(s.request.variable());
  v.set_unit(s.request.unit());
  v.set_value_min(s.request.value_min());
  v.set_value_max(s.request.value_max());
  v.set_strategy(s.request.strategy());
  v.set_reading_budget(s.request.reading_budget());
  v.set_active(s.ended_ms == 0);
  v.set_ended_unix_ms(s.ended_ms);
  v.set_created_unix_ms(s.created_ms);
  v.set_max_gps_accuracy_m(s.request.max_gps_accuracy_m());
  v.set_start(s.request.start());
  v.set_start_team_size(s.request.start_team_size());
  *v.mutable_obstacles() = s.request.obstacles();
  v.set_grid_defined(s.spec.has_value());
  api::Grid* g = v.mutable_grid();
  g->set_cell_size_m(s.request.grid().cell_size_m());
  g->set_width_cells(s.request.grid().width_cells());
  g->set_height_cells(s.request.grid().height_cells());
  if (s.spec) {
    g->set_origin_lat_deg(s.spec->origin_lat_deg);
    g->set_origin_lon_deg(s.spec->origin_lon_deg);
    const search::SbsWeights w = s.spec->WeightsFor(static_cast<int>(s.agents.size()));
    api::Weights* wt = v.mutable_weights();
    wt->set_expected_value(w.expected_value);
    wt->set_uncertainty(w.uncertainty);
    wt->set_prefer_center(w.prefer_center);
    wt->set_prefer_closeness(w.prefer_closeness);
    wt->set_prefer_current_goal(w.prefer_current_goal);
    wt->set_step_cost(w.step_cost);
  }
  v.set_agents(static_cast<uint32_t>(s.agents.size()));
  v.set_readings(static_cast<uint32_t>(s.readings.size()));
  if (admin) v.set_join_url(JoinUrlOf(base, s.id, s.join_token));
  return v;
}

api::AgentInfo AgentView(const SessionRecord& s, const AgentRecord& a, int64_t now_ms,
                         int64_t active_ms) {
  api::AgentInfo v;
  v.set_agent_id(a.agent_id);
  v.set_display_name(a.display_name);
  v.set_joined_unix_ms(a.joined_ms);
  v.set_last_seen_unix_ms(a.last_seen_ms);
  if (a.has_fix) *v.mutable_fix() = a.fix;
  if (s.spec && a.has_fix) {
    double x, y;
    s.spec->frame().ToLocal(a.fix.lat_deg(), a.fix.lon_deg(), &x, &y);
    int col, row;
    if (s.spec->grid.CellOf(x, y, &col, &row)) *v.mutable_cell() = CellOf(col, row);
  }
  v.set_readings(s.admission.readings_of(a.agent_id));
  if (a.goal) *v.mutable_goal() = GoalView(*a.goal);
  v.set_active(!a.left && a.last_seen_ms > 0 && now_ms - a.last_seen_ms <= active_ms);
  return v;
}

api::AgentList AgentListView(const SessionRecord& s, int64_t now_ms, int64_t active_ms) {
  api::AgentList list;
  for (const auto& [id, a] : s.agents) *list.add_agents() = AgentView(s, a, now_ms, active_ms);
  return list;
}

api::Reading ReadingView(const msg::Measurement& m, uint64_t index) {
  api::Reading r;
  r.set_reading_id(ReadingIdOf(m.measurement_id(), m.agent_id()));
  r.set_agent_id(m.agent_id());
  r.set_agent_seq(m.agent_seq());
  r.set_taken_unix_ms(m.taken_unix_ms());
  r.mutable_fix()->set_lat_deg(m.fix().lat_deg());
  r.mutable_fix()->set_lon_deg(m.fix().lon_deg());
  r.mutable_fix()->set_accuracy_m(std::isfinite(m.fix().accuracy_m()) ? m.fix().accuracy_m() : 0.0);
  *r.mutable_cell() = CellOf(m.position().col(), m.position().row());
  r.set_value(m.value());
  if (std::isfinite(m.vwc_m3m3())) r.mutable_sensor()->set_vwc_m3m3(m.vwc_m3m3());
  if (std::isfinite(m.temperature_c())) r.mutable_sensor()->set_temperature_c(m.temperature_c());
  if (std::isfinite(m.ec_us_cm())) r.mutable_sensor()->set_ec_us_cm(m.ec_us_cm());
  r.mutable_sensor()->set_sensor_id(m.sensor_id());
  r.set_source(m.source());
  r.set_index(index);
  return r;
}

api::MapSummary MapSummaryOf(const session::SessionSpec& spec, const msg::MapEstimate& map,
                             const std::vector<msg::Measurement>& readings) {
  api::MapSummary summary;
  summary.set_version(map.version());
  summary.set_measurement_count(map.measurement_count());
  api::Variogram* v = summary.mutable_variogram();
  v->set_model(map.variogram().model());
  v->set_nugget(map.variogram().nugget());
  v->set_psill(map.variogram().psill());
  v->set_range_m(map.variogram().range_m());
  v->set_fitted(map.variogram_fitted());
  v->set_converged(map.variogram_converged());
  summary.set_computed_unix_ms(map.computed_unix_ms());
  summary.set_provisional(map.provisional());
  summary.set_neighbourhood_nmax(map.neighbourhood_nmax());
  std::set<std::pair<int, int>> cells;
  for (const msg::Measurement& m : readings) cells.insert({m.position().col(), m.position().row()});
  summary.set_cells_sampled(static_cast<uint32_t>(cells.size()));
  double sum = 0.0;
  size_t free = 0;
  for (size_t g = 0; g < map.variance().size(); ++g) {
    if (spec.obstacles.blocked[g]) continue;
    sum += map.variance()[g];
    ++free;
  }
  summary.set_mean_variance(free ? sum / free : 0.0);
  const double reach = 2.0 * spec.grid.cell_size_m;
  summary.set_unmapped_reach_m(reach);
  summary.set_unmapped_share(UnmappedShare(spec, readings, reach));
  return summary;
}

msg::AgentState StateMessage(const SessionRecord& s, const AgentRecord& a, int64_t now_ms) {
  msg::AgentState state;
  state.session_id(s.id);
  state.agent_id(a.agent_id);
  state.stamp_unix_ms(now_ms);
  state.display_name(a.display_name);
  state.status(a.left ? msg::AGENT_LEFT : msg::AGENT_ACTIVE);
  state.fix().lat_deg(a.fix.lat_deg());
  state.fix().lon_deg(a.fix.lon_deg());
  state.fix().accuracy_m(a.fix.accuracy_m());
  state.heading_deg(a.fix.has_heading_deg() ? a.fix.heading_deg() : std::nan(""));
  state.readings(s.admission.readings_of(a.agent_id));
  state.source("phone");
  state.position().col(-1);
  state.position().row(-1);
  if (s.spec && a.has_fix) {
    double x, y;
    s.spec->frame().ToLocal(a.fix.lat_deg(), a.fix.lon_deg(), &x, &y);
    state.position().east_m(x);
    state.position().north_m(y);
    int col, row;
    if (s.spec->grid.CellOf(x, y, &col, &row)) {
      state.position().col(col);
      state.position().row(row);
    }
  }
  return state;
}

msg::Measurement MeasurementMessage(const std::string& session_id, const std::string& agent_id,
                                    const api::MeasurementRequest& r, uint32_t agent_seq,
                                    int64_t now_ms, const session::SessionSpec& spec) {
  msg::Measurement m;
  m.session_id(session_id);
  m.measurement_id(agent_id + ":" + r.reading_id());
  m.agent_id(agent_id);
  m.agent_seq(agent_seq);
  m.taken_unix_ms(TakenOnGatewayClock(r, now_ms));
  m.phone_taken_unix_ms(r.sent_unix_ms() != 0 ? r.taken_unix_ms() : 0);
  m.published_unix_ms(now_ms);
  m.fix().lat_deg(r.fix().lat_deg());
  m.fix().lon_deg(r.fix().lon_deg());
  m.fix().accuracy_m(r.fix().accuracy_m());
  double x, y;
  spec.frame().ToLocal(r.fix().lat_deg(), r.fix().lon_deg(), &x, &y);
  m.position().east_m(x);
  m.position().north_m(y);
  m.value(r.value());
  m.vwc_m3m3(r.sensor().has_vwc_m3m3() ? r.sensor().vwc_m3m3() : std::nan(""));
  m.temperature_c(r.sensor().has_temperature_c() ? r.sensor().temperature_c() : std::nan(""));
  m.ec_us_cm(r.sensor().has_ec_us_cm() ? r.sensor().ec_us_cm() : std::nan(""));
  m.sensor_id(r.sensor().sensor_id());
  m.source(r.source().empty() ? "phone" : r.source());
  return m;
}

}  // namespace bionic::gateway
