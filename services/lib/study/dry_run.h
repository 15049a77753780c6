// `bionic study --dry-run`: how big a study is and how many CPU-hours it will take, from a
// short timing sample of its own runs, so that a user can size a cluster allocation before
// submitting it. Writes nothing.
#pragma once

#include <string>

#include "study/run_plan.h"
#include "study/study_config.h"

namespace bionic::study {

struct DryRunOptions {
  // Runs timed. Up to this many configurations get one run each (more runs each when the
  // study has fewer configurations); a larger study's configurations are split into this many
  // consecutive blocks and each block is timed with the run of its middle configuration.
  int sample_runs = 16;
  int jobs = 0;  // threads for the sample; 0: the study's --jobs
  Shard shard;   // also estimate this shard's part (when not the whole study)

  // Whether the options can be used; otherwise false, with "DryRunOptions.<field> …" in *error.
  bool IsValid(std::string* error) const;
};

struct DryRunEstimate {
  size_t configurations = 0;
  int maps = 0;
  size_t runs = 0;     // in the whole study
  size_t missing = 0;  // of those, not yet in OUT/runs
  size_t shard_runs = 0;
  size_t shard_missing = 0;
  size_t sampled = 0;
  double sample_cpu_s = 0.0;  // Σ CPU seconds of the sampled runs (thread time, not wall)
  double sample_wall_s = 0.0;
  double run_cpu_min_s = 0.0, run_cpu_max_s = 0.0;
  double map_cpu_s = 0.0;  // generating one map (the sample's mean)
  double study_cpu_h = 0.0;
  double missing_cpu_h = 0.0;
  double shard_missing_cpu_h = 0.0;
  int jobs = 1;
};

StatusOr<DryRunEstimate> EstimateStudy(const StudyConfig& config, const DryRunOptions& options);

// The estimate as lines for a terminal.
std::string FormatEstimate(const DryRunEstimate& estimate, const Shard& shard);

}  // namespace bionic::study
