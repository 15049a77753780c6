#include "session/map_patch.h"

#include <cstring>
#include <utility>
#include <vector>

namespace bionic::session {
namespace {

size_t CellsOf(const msg::MapEstimate& map) {
  return static_cast<size_t>(map.width_cells()) * map.height_cells();
}

bool LayersComplete(const msg::MapEstimate& map) {
  return map.estimate().size() == CellsOf(map) && map.variance().size() == CellsOf(map);
}

bool SameGridAndProducer(const msg::MapEstimate& a, const msg::MapEstimate& b) {
  return a.session_id() == b.session_id() && a.width_cells() == b.width_cells() &&
         a.height_cells() == b.height_cells() && a.cell_size_m() == b.cell_size_m() &&
         a.producer() == b.producer();
}

// Bitwise, so that a NaN (a cell no location reaches) equals itself and a change of sign of
// zero still counts.
bool Differs(double a, double b) { return std::memcmp(&a, &b, sizeof a) != 0; }

}  // namespace

std::optional<msg::MapPatch> MakePatch(const msg::MapEstimate& from, const msg::MapEstimate& to,
                                       size_t max_cells) {
  if (!SameGridAndProducer(from, to) || !LayersComplete(from) || !LayersComplete(to)) {
    return std::nullopt;
  }
  msg::MapPatch patch;
  const std::vector<double>& e0 = from.estimate();
  const std::vector<double>& v0 = from.variance();
  const std::vector<double>& e1 = to.estimate();
  const std::vector<double>& v1 = to.variance();
  for (size_t i = 0; i < e1.size(); ++i) {
    if (!Differs(e0[i], e1[i]) && !Differs(v0[i], v1[i])) continue;
    if (patch.cells().size() == max_cells) return std::nullopt;
    patch.cells().push_back(static_cast<uint32_t>(i));
    patch.estimate().push_back(e1[i]);
    patch.variance().push_back(v1[i]);
  }
  patch.session_id(to.session_id());
  patch.base_version(from.version());
  // The header without the layers: a copy of the small fields, not of the megabytes. Every
  // field of MapEstimate but the layers; map_patch_test's Map() sets each, so that one left
  // out here fails its round trip.
  msg::MapEstimate& header = patch.header();
  header.session_id(to.session_id());
  header.version(to.version());
  header.measurement_count(to.measurement_count());
  header.distinct_locations(to.distinct_locations());
  header.triggers(to.triggers());
  header.computed_unix_ms(to.computed_unix_ms());
  header.width_cells(to.width_cells());
  header.height_cells(to.height_cells());
  header.cell_size_m(to.cell_size_m());
  header.provisional(to.provisional());
  header.variogram(to.variogram());
  header.variogram_fitted(to.variogram_fitted());
  header.variogram_converged(to.variogram_converged());
  header.producer(to.producer());
  header.neighbourhood_nmax(to.neighbourhood_nmax());
  return patch;
}

size_t PatchBytes(const msg::MapPatch& patch) {
  return patch.cells().size() * (sizeof(uint32_t) + 2 * sizeof(double));
}

Status ApplyPatch(const msg::MapPatch& patch, msg::MapEstimate* map) {
  const msg::MapEstimate& header = patch.header();
  const std::string what = "map patch " + patch.session_id() + " v" +
                           std::to_string(patch.base_version()) + "→v" +
                           std::to_string(header.version());
  if (map->version() != patch.base_version()) {
    return Status::FailedPrecondition(what + ": the map held is v" +
                                      std::to_string(map->version()));
  }
  if (header.session_id() != patch.session_id() || !SameGridAndProducer(*map, header)) {
    return Status::InvalidArgument(what + ": another session, grid or producer than its base");
  }
  if (header.version() <= patch.base_version()) {
    return Status::InvalidArgument(what + ": the version does not rise");
  }
  if (!LayersComplete(*map)) return Status::FailedPrecondition(what + ": the base is incomplete");
  const size_t n = patch.cells().size();
  if (patch.estimate().size() != n || patch.variance().size() != n) {
    return Status::InvalidArgument(what + ": cells and values of different counts");
  }
  const size_t cells = CellsOf(*map);
  for (size_t k = 0; k < n; ++k) {
    if (patch.cells()[k] >= cells || (k > 0 && patch.cells()[k] <= patch.cells()[k - 1])) {
      return Status::InvalidArgument(what + ": cells off the grid or out of order");
    }
  }
  std::vector<double> estimate = std::move(map->estimate());
  std::vector<double> variance = std::move(map->variance());
  for (size_t k = 0; k < n; ++k) {
    estimate[patch.cells()[k]] = patch.estimate()[k];
    variance[patch.cells()[k]] = patch.variance()[k];
  }
  *map = header;
  map->estimate(std::move(estimate));
  map->variance(std::move(variance));
  return Status::Ok();
}

bool MapAssemblerOptions::IsValid(std::string* error) const {
  if (max_sessions == 0 || max_waiting_patches == 0) {
    *error = "MapAssemblerOptions.max_sessions and max_waiting_patches must be at least 1";
    return false;
  }
  return true;
}

MapAssembler::Held* MapAssembler::SessionFor(const std::string& session_id) {
  auto found = sessions_.find(session_id);
  if (found == sessions_.end()) {
    if (sessions_.size() >= options_.max_sessions && !sessions_.empty()) {
      auto oldest = sessions_.begin();
      for (auto it = sessions_.begin(); it != sessions_.end(); ++it) {
        if (it->second.touched < oldest->second.touched) oldest = it;
      }
      sessions_.erase(oldest);
    }
    found = sessions_.emplace(session_id, Held{}).first;
  }
  found->second.touched = ++clock_;
  return &found->second;
}

bool MapAssembler::ApplyWaiting(Held* held) {
  bool applied = false;
  auto& waiting = held->waiting;
  // Those that no longer can (their base is older than the map held) go.
  waiting.erase(waiting.begin(), waiting.lower_bound(held->map.version()));
  for (auto next = waiting.find(held->map.version()); next != waiting.end();
       next = waiting.find(held->map.version())) {
    const Status status = ApplyPatch(next->second, &held->map);
    if (!status.ok()) ++refused_;
    applied = applied || status.ok();
    waiting.erase(next);
    if (!status.ok()) break;
  }
  waiting.erase(waiting.begin(), waiting.lower_bound(held->map.version()));
  return applied;
}

const msg::MapEstimate* MapAssembler::OnMap(msg::MapEstimate map) {
  Held* held = SessionFor(map.session_id());
  if (held->map.version() != 0 && map.version() <= held->map.version()) return nullptr;
  held->map = std::move(map);
  ApplyWaiting(held);
  return &held->map;
}

const msg::MapEstimate* MapAssembler::OnPatch(msg::MapPatch patch) {
  if (patch.header().version() <= patch.base_version() || patch.session_id().empty()) {
    ++refused_;
    return nullptr;
  }
  Held* held = SessionFor(patch.session_id());
  if (held->map.version() != 0 && patch.header().version() <= held->map.version()) return nullptr;
  auto& waiting = held->waiting;
  waiting.insert_or_assign(patch.base_version(), std::move(patch));
  while (waiting.size() > options_.max_waiting_patches) waiting.erase(waiting.begin());
  if (held->map.version() == 0) return nullptr;
  return ApplyWaiting(held) ? &held->map : nullptr;
}

const msg::MapEstimate* MapAssembler::Find(const std::string& session_id) const {
  auto found = sessions_.find(session_id);
  if (found == sessions_.end() || found->second.map.version() == 0) return nullptr;
  return &found->second.map;
}

}  // namespace bionic::session
