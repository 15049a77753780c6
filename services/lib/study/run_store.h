// The results of finished runs, one CSV file per (configuration, map) under
// OUT/runs/<configuration key>/map_<index>.csv. A file is written whole or not at all, so a
// study that was killed resumes from the runs whose files exist.
#pragma once

#include <string>
#include <vector>

#include "core/status.h"
#include "study/simulation.h"

namespace bionic::study {

class RunStore {
 public:
  explicit RunStore(std::string out_dir) : out_dir_(std::move(out_dir)) {}

  std::string PathFor(const std::string& key, int map) const;
  bool Has(const std::string& key, int map, int expected_steps) const;
  Status Write(const std::string& key, int map, const RunResult& result) const;
  StatusOr<std::vector<StepMetrics>> Read(const std::string& key, int map) const;

 private:
  std::string out_dir_;
};

}  // namespace bionic::study
