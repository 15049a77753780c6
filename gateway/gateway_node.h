// The gateway process: HTTPS for phones (and plain HTTP on loopback for the laptop), the
// Registry, and DDS — it publishes sessions, agent states and readings, and relays maps and
// goals to the phones' event streams.
#pragma once

#include <functional>
#include <ostream>
#include <string>

#include "dds/participant.h"

namespace bionic::gateway {

struct GatewayOptions {
  int https_port = 8443;                 // 0: choose a free port
  int http_port = 8080;                  // loopback only; 0: choose
  std::string bind_address = "0.0.0.0";  // HTTPS
  bool https = true;
  std::string data_dir;     // certificate, tokens, journal; default: data dir/gateway
  std::string webapp_dir;   // the pages; default: the source tree's webapp/
  std::string admin_token;  // default: a new random one, printed at start
  // What the loopback listener asks for (RegistryOptions::laptop_key); default: the one in
  // data_dir/laptop.key, made there if missing (`bionic up` removes it to make a new one).
  std::string laptop_key;
  std::string public_host;  // in join URLs; default: the first LAN IPv4 address
  // Connections served at once per listener, each on its own thread (an open event stream
  // holds one); the loopback listener gets a quarter (all of them with https = false).
  int worker_threads = 1024;
  // From one address other than 127.0.0.1, per listener.
  int max_connections_per_ip = 64;
  // A request's head (idle keep-alive time included) must arrive within this, and its body
  // and answer within this again; event streams are exempt once open.
  int request_timeout_ms = 10000;
  int agent_silence_s = 120;  // a phone silent this long leaves the partition
  double rate_per_s = 10.0;   // requests per agent per second (burst rate_burst)
  double rate_burst = 20.0;
  // Called once both listeners are bound (with the ports chosen when 0 was asked for).
  std::function<void(int http_port, int https_port)> on_listening;

  bool IsValid(std::string* error) const;
};

Status RunGatewayNode(dds::Participant& participant, const GatewayOptions& options,
                      const std::function<bool()>& stop, std::ostream& out);

}  // namespace bionic::gateway
