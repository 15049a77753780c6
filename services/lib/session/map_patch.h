// Map patches: the cells of a session's map that changed from one version to the next
// (MapPatch.idl). The kriging service sends a version that changed few cells as a patch, and
// every reader of maps puts the versions together again with a MapAssembler (a service node
// through session::OnMaps, map_subscription.h):
//
//   session::MapAssembler maps;
//   if (const msg::MapEstimate* m = maps.OnMap(std::move(full_map))) Use(*m);
//   if (const msg::MapEstimate* m = maps.OnPatch(std::move(patch))) Use(*m);  // or waits
#pragma once

#include <bionic/msg/MapEstimate.h>
#include <bionic/msg/MapPatch.h>

#include <cstddef>
#include <cstdint>
#include <map>
#include <optional>
#include <string>

#include "core/status.h"

namespace bionic::session {

// The patch that turns `from` into `to` (same session and grid, every layer complete): the
// cells whose estimate or variance differ in any bit, with `to`'s header and triggers. Empty
// when more than `max_cells` differ, or when the two cannot be patched (another session, grid
// or producer, layers of the wrong size): `to` then goes out whole.
std::optional<msg::MapPatch> MakePatch(const msg::MapEstimate& from, const msg::MapEstimate& to,
                                       size_t max_cells);
// Bytes of a patch's layers on the wire: 20 per cell (index, estimate, variance).
size_t PatchBytes(const msg::MapPatch& patch);
// Applies `patch` to `*map`, which must be its base version with layers of its grid's size;
// otherwise an error says why and `*map` is unchanged.
Status ApplyPatch(const msg::MapPatch& patch, msg::MapEstimate* map);

struct MapAssemblerOptions {
  // Sessions held at once; a new one beyond it makes room by letting go of the one updated
  // longest ago (its next full map brings it back).
  size_t max_sessions = 256;
  // Patches per session kept while their base has not arrived (patches and full maps travel on
  // two topics, so a patch can come before the full map it applies to); the oldest go first.
  size_t max_waiting_patches = 32;

  // Whether the options can be used; otherwise false, with "MapAssemblerOptions.<field> …" in
  // *error.
  bool IsValid(std::string* error) const;
};

// The newest map of each session, put together from full maps and patches. A full map
// replaces the session's map when its version is newer; a patch applies when its base is the
// map held, else waits for it; a patch or map older than the held one is dropped.
class MapAssembler {
 public:
  // Requires options.IsValid().
  explicit MapAssembler(const MapAssemblerOptions& options = {}) : options_(options) {}

  // The session's map after this sample when it changed (valid until the next call), else
  // null (an older version, a patch that waits or cannot apply).
  const msg::MapEstimate* OnMap(msg::MapEstimate map);
  const msg::MapEstimate* OnPatch(msg::MapPatch patch);
  // The session's newest map, if one is held.
  const msg::MapEstimate* Find(const std::string& session_id) const;
  // The session is gone: its map and waiting patches go.
  void Forget(const std::string& session_id) { sessions_.erase(session_id); }
  size_t sessions() const { return sessions_.size(); }
  // Patches refused as malformed (cells and values of different counts, a cell off the grid,
  // another grid or producer than their base's).
  uint64_t refused_patches() const { return refused_; }

 private:
  struct Held {
    msg::MapEstimate map;                       // version 0: none yet, only waiting patches
    std::map<uint64_t, msg::MapPatch> waiting;  // by base version
    uint64_t touched = 0;
  };
  Held* SessionFor(const std::string& session_id);
  // Applies the waiting patches that continue the held map; true if any did.
  bool ApplyWaiting(Held* held);

  MapAssemblerOptions options_;
  std::map<std::string, Held> sessions_;
  uint64_t clock_ = 0;
  uint64_t refused_ = 0;
};

}  // namespace bionic::session
