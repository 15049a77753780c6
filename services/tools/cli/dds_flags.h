// The DDS flags every command that joins DDS shares: --domain and --localhost, on top of the
// environment (BIONIC_DOMAIN_ID, BIONIC_DDS_LOCALHOST, BIONIC_DDS_PROFILES).
#pragma once

#include <memory>
#include <string>

#include <CLI/CLI.hpp>

#include "dds/dds_options.h"

namespace bionic::cli {

struct DdsFlags {
  int domain = -1;
  bool localhost = false;
};

void AddDdsFlags(CLI::App* app, DdsFlags* flags);
StatusOr<dds::DdsOptions> ResolveDds(const DdsFlags& flags, const std::string& participant_name);

}  // namespace bionic::cli
