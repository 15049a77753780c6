// Building a ServiceStatus heartbeat from a service's counters.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "dds/topics.h"

namespace bionic::dds {

msg::ServiceStatus MakeServiceStatus(const std::string& service_id, const std::string& kind,
                                     const std::vector<std::string>& sessions,
                                     const std::map<std::string, uint64_t>& counters,
                                     const std::string& detail = "");

// "kriging-0@laptop:1234": the kind-instance, host and process, unique on a network.
std::string ServiceId(const std::string& instance);

}  // namespace bionic::dds
