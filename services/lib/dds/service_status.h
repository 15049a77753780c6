// Building a ServiceStatus heartbeat from a service's counters. The kriging, planner and
// recorder services and the gateway each publish one periodically (ServicePump::Every);
// `bionic status`, the launcher, the gateway and kriging peers read them to see who is up, which
// sessions each serves and what it has accepted and rejected.
//
//   const std::string id = dds::ServiceId(options.instance_id);   // once, at start
//   pump.Every(std::chrono::seconds(1), [&] {
//     (void)status->Write(dds::MakeServiceStatus(id, "planner", sessions, counters));
//   });
//
// The kriging service adds its claims and loads, and the gateway its map claims, to the message
// they get back.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "dds/topics.h"

namespace bionic::dds {

// A heartbeat stamped now (NowUnixMs). `service_id` is the key (ServiceId), `kind` the service's
// kind ("kriging", "planner", "recorder", "gateway"), `sessions` the sessions it
// serves, `counters` its counters by name (in name order), `detail` free text for people.
// The claims and loads are left empty.
msg::ServiceStatus MakeServiceStatus(const std::string& service_id, const std::string& kind,
                                     const std::vector<std::string>& sessions,
                                     const std::map<std::string, uint64_t>& counters,
                                     const std::string& detail = "");

// "kriging-0@laptop:1234": `instance` (the kind and instance, e.g. "kriging-0"), then this
// host's name and process id, so unique on a network while hosts' names are. A restarted
// process gets a new id.
std::string ServiceId(const std::string& instance);

}  // namespace bionic::dds
