// Routes of a session's life and its exports (docs/api.md): ending a session from the laptop,
// and the readings (CSV, GeoJSON) and the map (GeoTIFF) as files named after the session.
// Registered before RegisterRoutes, whose last route serves the web app for every other path.
#pragma once

#include <httplib.h>

#include "gateway/http_api.h"
#include "gateway/registry.h"
#include "gateway/routes.h"

namespace bionic::gateway {

void RegisterSessionRoutes(Routes& routes, Registry& registry, Publisher& publisher);

}  // namespace bionic::gateway
