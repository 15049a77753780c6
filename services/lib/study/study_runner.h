// Running a study: every configuration on every map, on several threads, skipping the runs a
// previous (killed) invocation finished, with a progress line on stderr.
#pragma once

#include <functional>
#include <ostream>

#include "fields/fbm.h"
#include "study/run_plan.h"
#include "study/study_config.h"

namespace bionic::study {

struct StudyProgress {
  size_t done = 0;  // runs finished, including those found from an earlier invocation
  size_t total = 0;
  size_t resumed = 0;  // of `done`, found on disk
  double elapsed_s = 0.0;
  double eta_s = 0.0;
};

struct StudySummary {
  size_t runs = 0;
  size_t resumed = 0;
  double wall_s = 0.0;
  double run_cpu_s = 0.0;  // Σ seconds spent inside runs
};

// The ground truth of map `index` (deterministic for the configuration's seed).
StatusOr<fields::Field> StudyMap(const StudyConfig& config, int index);

// The seed of the simulated run on map `index` (every configuration uses the same one).
uint64_t RunSeed(const StudyConfig& config, int map);

// Runs what is missing and writes OUT/study.json, OUT/runs/…; refuses to mix results when
// OUT already holds a different study (a different fingerprint).
StatusOr<StudySummary> RunStudy(const StudyConfig& config,
                                const std::function<void(const StudyProgress&)>& progress);
// The same for one shard's runs only (see run_plan.h); progress counts the shard's runs.
StatusOr<StudySummary> RunStudy(const StudyConfig& config, const Shard& shard,
                                const std::function<void(const StudyProgress&)>& progress);

// OK when OUT holds no study yet or the same study; FailedPrecondition when its study.json
// records a different one. Writes nothing.
Status CheckFingerprint(const StudyConfig& config);

// "[#########.........]  523/1400  37%  6m12s elapsed, ETA 10m31s"
std::string FormatProgress(const StudyProgress& progress);

}  // namespace bionic::study
