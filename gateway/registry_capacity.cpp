// The Registry's admission of sessions against the kriging service's memory budget
// (docs/geostatistics.md, "Capacity").
#include <algorithm>
#include <string>

#include "gateway/registry.h"

namespace bionic::gateway {

namespace {

// What the kriging service can hold for a session on `g` up to `readings` readings, bytes.
size_t KrigingBytesAt(const api::Grid& g, size_t readings, const session::KrigingBudget& budget) {
  GridSpec grid;
  grid.width = static_cast<int>(g.width_cells());
  grid.height = static_cast<int>(g.height_cells());
  return session::SessionKrigingBytesAtMost(grid, readings, budget.local);
}

}  // namespace

size_t Registry::KrigingBytesOf(const SessionRecord& s) const {
  const size_t readings =
      s.ended_ms == 0 ? static_cast<size_t>(options_.max_readings_per_session) : s.readings.size();
  return KrigingBytesAt(s.request.grid(), readings, options_.kriging_budget);
}

size_t Registry::KrigingBytesCommitted() const {
  size_t bytes = 0;
  for (const auto& [id, s] : sessions_) bytes += KrigingBytesOf(s);
  return bytes;
}

Status Registry::AdmitKriging(const api::CreateSessionRequest& r) const {
  const session::KrigingBudget& budget = options_.kriging_budget;
  const size_t need = KrigingBytesAt(r.grid(), options_.max_readings_per_session, budget);
  const std::string grid =
      "a grid of " +
      std::to_string(static_cast<uint64_t>(r.grid().width_cells()) * r.grid().height_cells()) +
      " cells";
  const std::string of_budget = std::to_string(budget.memory_mib) + " MiB";
  if (need > budget.memory_bytes()) {
    return Status::InvalidArgument(
        grid + " can make the kriging service hold up to " + std::to_string(session::MibOf(need)) +
        " MiB at " + std::to_string(options_.max_readings_per_session) +
        " readings, more than its whole budget of " + of_budget + ": ask for fewer cells");
  }
  const size_t committed = KrigingBytesCommitted();
  if (committed + need > budget.memory_bytes()) {
    const size_t free = budget.memory_bytes() - std::min(committed, budget.memory_bytes());
    return Status::ResourceExhausted(
        "the kriging service's memory is committed to the sessions it keeps: " + grid +
        " needs up to " + std::to_string(session::MibOf(need)) + " MiB, and " +
        std::to_string(free >> 20) + " of its " + of_budget +
        " are free; end or delete a session, or ask for a smaller grid");
  }
  return Status::Ok();
}

}  // namespace bionic::gateway
