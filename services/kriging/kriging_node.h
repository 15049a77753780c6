// The kriging service on DDS: SessionConfig, Measurement, MapEstimate (of others) and
// ServiceStatus (of peers) in, MapEstimate and ServiceStatus out. The logic is KrigingService;
// this file only moves samples.
#pragma once

#include <functional>

#include "dds/participant.h"
#include "kriging/kriging_service.h"

namespace bionic::kriging {

// Runs until `stop` returns true (it is checked at least every 100 ms).
Status RunKrigingNode(dds::Participant& participant, const KrigingServiceOptions& options,
                      const std::function<bool()>& stop);

}  // namespace bionic::kriging
