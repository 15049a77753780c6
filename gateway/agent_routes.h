// The routes of one session's people (docs/api.md): joining, the laptop revoking an agent and
// listing them, and what a phone posts and asks: its state, its goal, its readings.
#pragma once

#include <httplib.h>

#include "gateway/http_api.h"
#include "gateway/registry.h"
#include "gateway/routes.h"

namespace bionic::gateway {

void RegisterAgentRoutes(Routes& routes, Registry& registry, Publisher& publisher);

}  // namespace bionic::gateway
