#include "gateway/certificate.h"

#include <arpa/inet.h>
#include <ifaddrs.h>
#include <netinet/in.h>
#include <openssl/evp.h>
#include <openssl/pem.h>
#include <openssl/rand.h>
#include <openssl/x509.h>
#include <openssl/x509v3.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <memory>

namespace bionic::gateway {
namespace {

namespace fs = std::filesystem;

struct FileCloser {
  void operator()(FILE* f) const {
    if (f) std::fclose(f);
  }
};
using File = std::unique_ptr<FILE, FileCloser>;

std::string Fingerprint(X509* cert) {
  unsigned char digest[EVP_MAX_MD_SIZE];
  unsigned int length = 0;
  X509_digest(cert, EVP_sha256(), digest, &length);
  std::string out;
  char hex[4];
  for (unsigned int i = 0; i < length; ++i) {
    std::snprintf(hex, sizeof hex, "%02X", digest[i]);
    if (i) out += ':';
    out += hex;
  }
  return out;
}

std::vector<std::string> AltNames(X509* cert) {
  std::vector<std::string> names;
  auto* general =
      static_cast<GENERAL_NAMES*>(X509_get_ext_d2i(cert, NID_subject_alt_name, nullptr, nullptr));
  if (general == nullptr) return names;
  for (int i = 0; i < sk_GENERAL_NAME_num(general); ++i) {
    const GENERAL_NAME* name = sk_GENERAL_NAME_value(general, i);
    if (name->type == GEN_DNS) {
      names.push_back(reinterpret_cast<const char*>(ASN1_STRING_get0_data(name->d.dNSName)));
    } else if (name->type == GEN_IPADD && ASN1_STRING_length(name->d.iPAddress) == 4) {
      char text[INET_ADDRSTRLEN];
      inet_ntop(AF_INET, ASN1_STRING_get0_data(name->d.iPAddress), text, sizeof text);
      names.push_back(text);
    }
  }
  GENERAL_NAMES_free(general);
  return names;
}

Status Create(const std::string& cert_path, const std::string& key_path,
              const std::vector<std::string>& dns, const std::vector<std::string>& ips) {
  std::unique_ptr<EVP_PKEY, decltype(&EVP_PKEY_free)> key(EVP_EC_gen("P-256"), EVP_PKEY_free);
  std::unique_ptr<X509, decltype(&X509_free)> cert(X509_new(), X509_free);
  if (!key || !cert) return Status::Internal("OpenSSL could not make a key and certificate");
  X509_set_version(cert.get(), 2);  // v3, for the extensions
  unsigned char serial[16];
  RAND_bytes(serial, sizeof serial);
  serial[0] &= 0x7f;
  BIGNUM* bn = BN_bin2bn(serial, sizeof serial, nullptr);
  BN_to_ASN1_INTEGER(bn, X509_get_serialNumber(cert.get()));
  BN_free(bn);
  X509_gmtime_adj(X509_getm_notBefore(cert.get()), -24 * 3600);
  X509_gmtime_adj(X509_getm_notAfter(cert.get()), 825L * 24 * 3600);  // browsers' limit
  X509_set_pubkey(cert.get(), key.get());
  X509_NAME* name = X509_get_subject_name(cert.get());
  const std::string cn = "Bionic Swarm gateway " + (dns.empty() ? std::string("laptop") : dns[0]);
  X509_NAME_add_entry_by_txt(name, "CN", MBSTRING_UTF8,
                             reinterpret_cast<const unsigned char*>(cn.c_str()), -1, -1, 0);
  X509_set_issuer_name(cert.get(), name);

  std::string san;
  // Appended piece by piece: GCC 12 warns falsely (-Wrestrict, its bug 105329) on
  // `const char* + std::string&&` here.
  const auto add = [&san](const char* kind, const std::string& value) {
    if (!san.empty()) san += ',';
    san += kind;
    san += value;
  };
  for (const std::string& d : dns) add("DNS:", d);
  for (const std::string& ip : ips) add("IP:", ip);
  X509V3_CTX ctx;
  X509V3_set_ctx_nodb(&ctx);
  X509V3_set_ctx(&ctx, cert.get(), cert.get(), nullptr, nullptr, 0);
  const std::pair<int, std::string> extensions[] = {
      {NID_subject_alt_name, san},
      {NID_basic_constraints, "critical,CA:FALSE"},
      // An ECDSA key signs the handshake; keyEncipherment is RSA key transport, which RFC 8813
      // forbids for EC keys. A certificate made earlier with it is kept: phones trust its
      // fingerprint, and browsers accept it.
      {NID_key_usage, "critical,digitalSignature"},
      {NID_ext_key_usage, "serverAuth"}};
  for (const auto& [nid, value] : extensions) {
    X509_EXTENSION* ext = X509V3_EXT_conf_nid(nullptr, &ctx, nid, value.c_str());
    if (ext == nullptr) return Status::Internal("OpenSSL rejected extension " + value);
    X509_add_ext(cert.get(), ext, -1);
    X509_EXTENSION_free(ext);
  }
  if (X509_sign(cert.get(), key.get(), EVP_sha256()) == 0) {
    return Status::Internal("OpenSSL could not sign the certificate");
  }
  {
    // The key is readable by this user only.
    const mode_t old = umask(077);
    File kf(std::fopen(key_path.c_str(), "wb"));
    umask(old);
    if (!kf ||
        PEM_write_PrivateKey(kf.get(), key.get(), nullptr, nullptr, 0, nullptr, nullptr) != 1) {
      return Status::Unavailable("cannot write " + key_path);
    }
  }
  File cf(std::fopen(cert_path.c_str(), "wb"));
  if (!cf || PEM_write_X509(cf.get(), cert.get()) != 1) {
    return Status::Unavailable("cannot write " + cert_path);
  }
  return Status::Ok();
}

}  // namespace

StatusOr<Certificate> LoadOrCreateCertificate(const std::string& dir,
                                              const std::vector<std::string>& dns_names,
                                              const std::vector<std::string>& ip_addresses) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) return Status::Unavailable("cannot create " + dir);
  Certificate c;
  c.cert_path = (fs::path(dir) / "gateway-cert.pem").string();
  c.key_path = (fs::path(dir) / "gateway-key.pem").string();
  if (!fs::exists(c.cert_path) || !fs::exists(c.key_path)) {
    std::vector<std::string> dns = dns_names, ips = ip_addresses;
    dns.push_back("localhost");
    ips.push_back("127.0.0.1");
    BIONIC_RETURN_IF_ERROR(Create(c.cert_path, c.key_path, dns, ips));
  }
  File f(std::fopen(c.cert_path.c_str(), "rb"));
  if (!f) return Status::Unavailable("cannot read " + c.cert_path);
  std::unique_ptr<X509, decltype(&X509_free)> cert(
      PEM_read_X509(f.get(), nullptr, nullptr, nullptr), X509_free);
  if (!cert)
    return Status::DataLoss(c.cert_path + " is not a PEM certificate; delete it to remake it");
  c.sha256 = Fingerprint(cert.get());
  c.names = AltNames(cert.get());
  return c;
}

std::vector<std::string> LocalIpv4Addresses() {
  std::vector<std::string> out;
  ifaddrs* list = nullptr;
  if (getifaddrs(&list) != 0) return out;
  for (ifaddrs* a = list; a != nullptr; a = a->ifa_next) {
    if (a->ifa_addr == nullptr || a->ifa_addr->sa_family != AF_INET) continue;
    char text[INET_ADDRSTRLEN];
    inet_ntop(AF_INET, &reinterpret_cast<sockaddr_in*>(a->ifa_addr)->sin_addr, text, sizeof text);
    if (std::string(text).rfind("127.", 0) == 0) continue;
    out.push_back(text);
  }
  freeifaddrs(list);
  return out;
}

std::string JoinHostWarning(const std::string& public_host, const std::vector<std::string>& ips,
                            const std::string& host_name) {
  if (!public_host.empty() || !ips.empty()) return "";
  return "the laptop has no network address but loopback, so the join link and QR code name it '" +
         host_name +
         "', which phones usually cannot look up: join the laptop to the phones' Wi-Fi or "
         "hotspot and restart `bionic up`, or start it with --public-host <address>";
}

std::string HostName() {
  char host[256] = "localhost";
  gethostname(host, sizeof host - 1);
  return host;
}

}  // namespace bionic::gateway
