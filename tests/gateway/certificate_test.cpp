// The self-signed certificate as a TLS client sees it: an ECDSA key, the names the join link
// uses, and the key usages RFC 8813 allows for an EC key. No network.
#include "gateway/certificate.h"

#include <gtest/gtest.h>
#include <openssl/pem.h>
#include <openssl/x509v3.h>

#include <cstdio>
#include <filesystem>
#include <memory>

namespace bionic::gateway {
namespace {

namespace fs = std::filesystem;

std::unique_ptr<X509, decltype(&X509_free)> ReadPem(const std::string& path) {
  std::unique_ptr<std::FILE, decltype(&std::fclose)> file(std::fopen(path.c_str(), "rb"),
                                                          std::fclose);
  X509* cert = file ? PEM_read_X509(file.get(), nullptr, nullptr, nullptr) : nullptr;
  return {cert, X509_free};
}

fs::path FreshDir(const std::string& name) {
  const fs::path dir = fs::path(::testing::TempDir()) / name;
  fs::remove_all(dir);
  return dir;
}

TEST(Certificate, AnEcKeySignsAndNeverEnciphers) {
  const fs::path dir = FreshDir("bionic_certificate_usage");
  auto made = LoadOrCreateCertificate(dir.string(), {"field-laptop"}, {"192.0.2.7"});
  ASSERT_TRUE(made.ok()) << made.status().ToString();
  auto cert = ReadPem(made->cert_path);
  ASSERT_NE(cert, nullptr);
  EXPECT_EQ(EVP_PKEY_get_base_id(X509_get0_pubkey(cert.get())), EVP_PKEY_EC);
  // RFC 8813: an ECDSA key carries digitalSignature; keyEncipherment is for RSA key transport.
  const uint32_t usage = X509_get_key_usage(cert.get());
  EXPECT_TRUE(usage & KU_DIGITAL_SIGNATURE);
  EXPECT_FALSE(usage & KU_KEY_ENCIPHERMENT);
  EXPECT_EQ(X509_get_extended_key_usage(cert.get()) & XKU_SSL_SERVER, XKU_SSL_SERVER);
  EXPECT_EQ(X509_check_host(cert.get(), "field-laptop", 0, 0, nullptr), 1);
  EXPECT_EQ(X509_check_ip_asc(cert.get(), "192.0.2.7", 0), 1);
  EXPECT_EQ(X509_check_ip_asc(cert.get(), "127.0.0.1", 0), 1);
  EXPECT_EQ(X509_check_host(cert.get(), "localhost", 0, 0, nullptr), 1);
  EXPECT_EQ(X509_check_host(cert.get(), "other-laptop", 0, 0, nullptr), 0);
}

TEST(Certificate, ASecondStartKeepsTheFingerprint) {
  const fs::path dir = FreshDir("bionic_certificate_kept");
  auto first = LoadOrCreateCertificate(dir.string(), {"field-laptop"}, {});
  ASSERT_TRUE(first.ok()) << first.status().ToString();
  auto second = LoadOrCreateCertificate(dir.string(), {"field-laptop"}, {});
  ASSERT_TRUE(second.ok()) << second.status().ToString();
  EXPECT_EQ(first->sha256, second->sha256);
  EXPECT_EQ(fs::status(first->key_path).permissions() & fs::perms::group_all, fs::perms::none);
  EXPECT_EQ(fs::status(first->key_path).permissions() & fs::perms::others_all, fs::perms::none);
}

}  // namespace
}  // namespace bionic::gateway
