#include "dds/dds_options.h"

#include <filesystem>

#include "core/env.h"

namespace bionic::dds {

StatusOr<DdsOptions> DdsOptions::FromEnvironment() {
  DdsOptions options;
  StatusOr<int> domain = GetEnvInt("BIONIC_DOMAIN_ID", options.domain_id, 0, 232);
  if (!domain.ok()) return domain.status();
  options.domain_id = *domain;
  options.profiles_file =
      GetEnvString("BIONIC_DDS_PROFILES", GetEnvString("FASTRTPS_DEFAULT_PROFILES_FILE", ""));
  StatusOr<bool> localhost = GetEnvBool("BIONIC_DDS_LOCALHOST", options.localhost_only);
  if (!localhost.ok()) return localhost.status();
  options.localhost_only = *localhost;
  StatusOr<int> drop =
      GetEnvInt("BIONIC_DDS_DROP_FRAGMENTS", options.drop_fragments_percent, 0, 100);
  if (!drop.ok()) return drop.status();
  options.drop_fragments_percent = *drop;
  std::string error;
  if (!options.IsValid(&error)) return Status::InvalidArgument(error);
  return options;
}

bool DdsOptions::IsValid(std::string* error) const {
  if (domain_id < 0 || domain_id > 232) {
    *error = "DdsOptions.domain_id must be in [0, 232], got " + std::to_string(domain_id);
    return false;
  }
  if (!profiles_file.empty() && !std::filesystem::is_regular_file(profiles_file)) {
    *error = "DdsOptions.profiles_file '" + profiles_file + "' is not a readable file";
    return false;
  }
  if (max_local_participants < 1 || max_local_participants > 120) {
    *error = "DdsOptions.max_local_participants must be in [1, 120], got " +
             std::to_string(max_local_participants);
    return false;
  }
  if (drop_fragments_percent < 0 || drop_fragments_percent > 100) {
    *error = "DdsOptions.drop_fragments_percent must be in [0, 100], got " +
             std::to_string(drop_fragments_percent);
    return false;
  }
  if (drop_fragments_percent > 0 && !localhost_only) {
    *error = "DdsOptions.drop_fragments_percent needs localhost_only (BIONIC_DDS_LOCALHOST=1)";
    return false;
  }
  if (participant_name.empty()) {
    *error = "DdsOptions.participant_name must not be empty";
    return false;
  }
  return true;
}

}  // namespace bionic::dds
