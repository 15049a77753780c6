// How both kriging engines take a new variogram model: they rebuild with it, and if that fails
// they go back to the model that worked and rebuild again, so a session never serves maps of a
// model it could not krige with.
#pragma once

#include "core/status.h"
#include "geostat/variogram_model.h"

namespace bionic::geostat {

// Sets *model to `next` and calls `rebuild()`. On failure restores the previous model and calls
// `rebuild()` again; returns the first failure (or the second, if even that fails).
template <typename Rebuild>
Status RebuildWithOrRestore(VariogramModel* model, const VariogramModel& next, Rebuild rebuild) {
  const VariogramModel previous = *model;
  *model = next;
  const Status status = rebuild();
  if (!status.ok()) {
    *model = previous;
    BIONIC_RETURN_IF_ERROR(rebuild());
  }
  return status;
}

}  // namespace bionic::geostat
