// Variogram models for the geostatistics tests, written as gstat's vgm() takes them: the
// model, the nugget, the partial sill and the range (metres), and the shape where it applies.
#pragma once

#include "geostat/variogram_model.h"

namespace bionic::testing {

inline geostat::VariogramModel Model(geostat::ModelType type, double nugget, double psill,
                                     double range, double shape = 0.5) {
  return {.type = type, .nugget = nugget, .psill = psill, .range = range, .shape = shape};
}

}  // namespace bionic::testing
