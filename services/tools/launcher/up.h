// `bionic up`: the services of a real field session on this machine — recorder, kriging,
// planner and the gateway — each its own process, restarted if it dies, stopped together on
// Ctrl-C. No simulated agents: phones (or `bionic simagent`) provide the readings.
#pragma once

#include <cstddef>
#include <ostream>
#include <string>
#include <vector>

#include "core/status.h"

namespace bionic::launcher {

struct UpOptions {
  std::string store_path;          // empty: DefaultStorePath()
  int domain_id = -1;              // -1: BIONIC_DOMAIN_ID or 0
  bool localhost_only = false;     // BIONIC_DDS_LOCALHOST
  int https_port = 8443;           // the gateway's HTTPS port (all interfaces)
  int http_port = 8080;            // its plain HTTP port (loopback only)
  bool gateway = true;             // false: only the DDS services
  std::string gateway_data_dir;    // empty: the data directory/gateway
  std::string public_host;         // in join links and the certificate; empty: the LAN address
  size_t kriging_memory_mib = 0;   // the gateway's kriging budget; 0: its default
  std::vector<std::string> extra;  // further children: "name:arg1,arg2"
  std::string executable;          // empty: this binary
  // A TOML file of options (`bionic --config`): each child is started with it and reads its own
  // section; what `up` passes on the command line (store, ports, data folder) wins over it.
  std::string config_file;
  double duration_s = 0;  // 0: until Ctrl-C (tests set a limit)

  // Whether the options can be used; otherwise false, with "UpOptions.<field> …" in *error.
  bool IsValid(std::string* error) const;
};

Status RunUp(const UpOptions& options, std::ostream& out);

}  // namespace bionic::launcher
