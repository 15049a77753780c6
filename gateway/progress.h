// A progress figure that only falls as a field is covered, whatever the variogram fit does
// meanwhile (the mean kriging variance rises when a refit raises the sill).
#pragma once

#include <vector>

#include <bionic/msg/Measurement.h>

#include "session/session_spec.h"

namespace bionic::gateway {

// Share (0 to 1) of the free cells whose centre is farther than `reach_m` from every reading's
// position; 1 with no reading, 0 when every free cell has one within reach.
double UnmappedShare(const session::SessionSpec& spec,
                     const std::vector<msg::Measurement>& readings, double reach_m);

}  // namespace bionic::gateway
