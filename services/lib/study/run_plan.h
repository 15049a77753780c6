// Which runs a study consists of, and which of them one shard runs. Shards need no
// coordinator: the split is a function of the configuration and the shard number alone, so any
// machine, at any time, with any number of threads, runs the same subset into the shared
// output folder (each run file is written whole or not at all; see run_store.h).
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "core/status.h"
#include "study/study_config.h"

namespace bionic::study {

// Shard `index` of `count`, 0-based as the kriging service's `--shard I/N` (a Slurm array
// job runs them as --array=0-(N−1)).
struct Shard {
  int index = 0;
  int count = 1;

  bool IsWhole() const { return count == 1; }
  std::string ToString() const;  // "I/N"
};

// Parses "I/N" with 0 ≤ I < N.
StatusOr<Shard> ParseShard(const std::string& text);

// One run: configuration `config` (an index into StudyConfig::runs) on map `map`.
struct RunRef {
  size_t config = 0;
  int map = 0;

  bool operator==(const RunRef& o) const { return config == o.config && map == o.map; }
};

// Every run of the study in its canonical order, configuration-major: configuration 0 on maps
// 0…M−1, then configuration 1, …
std::vector<RunRef> StudyRuns(const StudyConfig& config);

// The runs of one shard: those whose place k in the canonical order has k mod N = I. A
// configuration's runs are consecutive in that order, so each shard gets every
// configuration's runs to within one — balanced in cost as well as in number, since the runs
// of one configuration cost about the same. Shards are disjoint and together are the study.
std::vector<RunRef> ShardRuns(const StudyConfig& config, const Shard& shard);

// Time steps one run of configuration `spec` takes (its share of the budget).
int RunSteps(const StudyConfig& config, const RunSpec& spec);

// The runs (of the whole study, or of `runs`) whose file in OUT/runs is missing or incomplete.
std::vector<RunRef> MissingRuns(const StudyConfig& config, const std::vector<RunRef>& runs);
std::vector<RunRef> MissingRuns(const StudyConfig& config);

}  // namespace bionic::study
