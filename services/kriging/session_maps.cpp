// KrigingSessions' maps: made from a session's kriging (or, before it starts, from the
// readings alone) and sent whole or, when few cells changed, as a patch (session/map_patch.h).
#include <utility>

#include "geostat/proxy_maps.h"
#include "kriging/kriging_sessions.h"
#include "session/map_patch.h"

namespace bionic::kriging {

msg::MapEstimate KrigingSessions::MakeMap(Session* s, int64_t now_ms) {
  msg::MapEstimate map;
  map.session_id(s->spec.session_id);
  map.version(++s->version);
  s->published_version = s->version;
  map.measurement_count(static_cast<uint32_t>(s->handed));
  map.computed_unix_ms(now_ms);
  map.width_cells(static_cast<uint32_t>(s->spec.grid.width));
  map.height_cells(static_cast<uint32_t>(s->spec.grid.height));
  map.cell_size_m(s->spec.grid.cell_size_m);
  map.producer(options_.instance_id);
  // One trigger per agent: its newest reading in the map (not only in this update), so a
  // planner that missed a map version still answers every reading; it answers only readings
  // newer than the last one it answered, which also covers a restart that re-krigs everything.
  for (const auto& [agent, index] : s->handed_newest) {
    const msg::Measurement& m = s->accepted[index];
    msg::MapTrigger t;
    t.agent_id(m.agent_id());
    t.measurement_id(m.measurement_id());
    t.agent_seq(m.agent_seq());
    int col = 0, row = 0;
    s->spec.grid.CellOf(m.position().east_m(), m.position().north_m(), &col, &row);
    t.col(col);
    t.row(row);
    t.east_m(m.position().east_m());
    t.north_m(m.position().north_m());
    map.triggers().push_back(t);
  }
  if (s->kriging->ready()) {
    map.provisional(false);
    map.estimate(s->kriging->estimate());
    map.variance(s->kriging->variance());
    map.distinct_locations(static_cast<uint32_t>(s->kriging->locations()));
    const geostat::VariogramModel& v = s->kriging->model_in_use();
    map.variogram().model(geostat::ModelName(v.type));
    map.variogram().nugget(v.nugget);
    map.variogram().psill(v.psill);
    map.variogram().range_m(v.range);
    map.variogram().shape(v.shape);
    map.variogram_fitted(s->kriging->last_fit().fitted);
    map.variogram_converged(s->kriging->last_fit().converged);
    map.neighbourhood_nmax(
        static_cast<uint32_t>(s->kriging->local() ? s->kriging->neighbourhood().nmax : 0));
  } else {
    // Before kriging starts: the mean of the readings, and distance to the nearest one as the
    // uncertainty, as the simulation study plans with.
    std::vector<Cell> cells;
    double sum = 0.0;
    for (size_t i = 0; i < s->handed; ++i) {
      const msg::Measurement& m = s->accepted[i];
      int col, row;
      s->spec.grid.CellOf(m.position().east_m(), m.position().north_m(), &col, &row);
      cells.push_back({col, row});
      sum += m.value();
    }
    std::vector<double> estimate, uncertainty;
    geostat::ProxyMaps(s->spec.obstacles.width, s->spec.obstacles.height, cells, &estimate,
                       &uncertainty);
    const double mean = cells.empty() ? 0.5 * (s->spec.value_min + s->spec.value_max)
                                      : sum / static_cast<double>(cells.size());
    estimate.assign(estimate.size(), mean);
    map.provisional(true);
    map.estimate(estimate);
    map.variance(uncertainty);
    map.distinct_locations(static_cast<uint32_t>(cells.size()));
  }
  return map;
}

double KrigingSessions::Send(Session& s, msg::MapEstimate map, int64_t now_ms,
                             std::vector<msg::MapEstimate>* maps,
                             std::vector<msg::MapPatch>* patches) {
  const double full_bytes = 16.0 * static_cast<double>(map.estimate().size());
  if (patches == nullptr) {
    maps->push_back(std::move(map));
    Count("maps_published");
    return full_bytes;
  }
  // Only against the version just before: readers hold no other of ours.
  std::optional<msg::MapPatch> patch;
  if (s.last_map.version() > 0 && s.last_map.version() + 1 == map.version()) {
    const auto max_cells = static_cast<size_t>(options_.patch_max_cell_fraction *
                                               static_cast<double>(map.estimate().size()));
    patch = session::MakePatch(s.last_map, map, max_cells);
  }
  s.last_map = std::move(map);
  if (patch) {
    const double bytes = static_cast<double>(session::PatchBytes(*patch));
    patches->push_back(std::move(*patch));
    Count("map_patches_published");
    s.last_map_out = false;
    SendFullMap(s, now_ms, maps);
    return bytes;
  }
  maps->push_back(s.last_map);
  Count("maps_published");
  s.last_map_out = true;
  s.next_full_ms = now_ms + options_.full_map_every_ms;
  return full_bytes;
}

void KrigingSessions::SendFullMap(Session& s, int64_t now_ms, std::vector<msg::MapEstimate>* maps) {
  if (s.last_map_out) return;
  if (now_ms < s.next_full_ms) {
    held_until_ms_ = std::min(held_until_ms_.value_or(s.next_full_ms), s.next_full_ms);
    return;
  }
  maps->push_back(s.last_map);
  Count("full_maps_after_patches");
  s.last_map_out = true;
  s.next_full_ms = now_ms + options_.full_map_every_ms;
}

}  // namespace bionic::kriging
