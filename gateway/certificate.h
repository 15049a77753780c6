// The gateway's HTTPS certificate: self-signed, made with OpenSSL at first start and kept in
// the data directory, so phones see the same fingerprint every session.
#pragma once

#include <string>
#include <vector>

#include "core/status.h"

namespace bionic::gateway {

struct Certificate {
  std::string cert_path;           // PEM
  std::string key_path;            // PEM, private key (mode 0600)
  std::string sha256;              // fingerprint, "AA:BB:…" as browsers show it
  std::vector<std::string> names;  // subject alternative names in the certificate
};

// Loads DIR/gateway-cert.pem and DIR/gateway-key.pem, or creates them: an ECDSA P-256 key and a
// certificate valid for 825 days whose subject alternative names are `dns_names` and
// `ip_addresses` (the laptop's host name and addresses; localhost and 127.0.0.1 are added).
StatusOr<Certificate> LoadOrCreateCertificate(const std::string& dir,
                                              const std::vector<std::string>& dns_names,
                                              const std::vector<std::string>& ip_addresses);

// The host's non-loopback IPv4 addresses (for the certificate and the join URL).
std::vector<std::string> LocalIpv4Addresses();
std::string HostName();

// What the laptop's page should warn about the join link's host, empty when nothing: with no
// LAN address (and no --public-host) the link names the laptop by its host name, which phones
// on a hotspot or a plain Wi-Fi cannot look up. `ips`: LocalIpv4Addresses().
std::string JoinHostWarning(const std::string& public_host, const std::vector<std::string>& ips,
                            const std::string& host_name);

}  // namespace bionic::gateway
