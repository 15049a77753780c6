#include "cli/dds_flags.h"

namespace bionic::cli {

void AddDdsFlags(CLI::App* app, DdsFlags* flags) {
  app->add_option("--domain", flags->domain, "DDS domain id (default: BIONIC_DOMAIN_ID or 0)");
  app->add_flag("--localhost", flags->localhost,
                "Keep DDS traffic on this host (default: BIONIC_DDS_LOCALHOST)");
}

StatusOr<dds::DdsOptions> ResolveDds(const DdsFlags& flags, const std::string& participant_name) {
  StatusOr<dds::DdsOptions> options = dds::DdsOptions::FromEnvironment();
  if (!options.ok()) return options.status();
  if (flags.domain >= 0) options->domain_id = flags.domain;
  if (flags.localhost) options->localhost_only = true;
  options->participant_name = participant_name;
  std::string error;
  if (!options->IsValid(&error)) return Status::InvalidArgument(error);
  return options;
}

}  // namespace bionic::cli
