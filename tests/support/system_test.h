// What a test of the whole system through the gateway's HTTP API works with: the in-process
// gateway and its HTTP client (gateway_under_test.h), the services as processes
// (services_under_test.h), waiting for a condition (eventually.h), and the names those tests
// use, brought in at once:
//
//   namespace bionic {
//   namespace {
//   using namespace system_test;
//   TEST(Season, …) { ServicesUnderTest services(kDomain, dir, "kriging-a"); … }
#pragma once

#include <chrono>
#include <filesystem>

#include "support/eventually.h"
#include "support/gateway_under_test.h"
#include "support/services_under_test.h"

namespace bionic::system_test {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
using nlohmann::json;
using testing::Api;
using testing::Body;
using testing::Eventually;
using testing::GatewayUnderTest;
using testing::ServicesUnderTest;

}  // namespace bionic::system_test
