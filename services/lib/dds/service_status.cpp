#include "dds/service_status.h"

#include <unistd.h>

#include "core/clock.h"

namespace bionic::dds {

msg::ServiceStatus MakeServiceStatus(const std::string& service_id, const std::string& kind,
                                     const std::vector<std::string>& sessions,
                                     const std::map<std::string, uint64_t>& counters,
                                     const std::string& detail) {
  msg::ServiceStatus status;
  status.service_id(service_id);
  status.kind(kind);
  status.stamp_unix_ms(NowUnixMs());
  status.sessions(sessions);
  for (const auto& [name, value] : counters) {
    msg::Counter c;
    c.name(name);
    c.value(value);
    status.counters().push_back(c);
  }
  status.detail(detail);
  return status;
}

std::string ServiceId(const std::string& instance) {
  char host[256] = "host";
  gethostname(host, sizeof host - 1);
  return instance + "@" + host + ":" + std::to_string(getpid());
}

}  // namespace bionic::dds
