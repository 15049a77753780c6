// The map routes of docs/api.md: the newest map of a session as JSON and as a PNG picture of
// either layer, each rendered once per version (a crowd of phones asking for the same picture
// costs one rendering).
#pragma once

#include <httplib.h>

#include "gateway/registry.h"
#include "gateway/routes.h"

namespace bionic::gateway {

// `max_side_px`: the picture's longer side at most this many pixels (the scale is capped).
void RegisterMapRoutes(Routes& routes, Registry& registry, int max_side_px);

}  // namespace bionic::gateway
