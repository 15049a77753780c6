// The results of finished runs, one CSV file per (configuration, map) under
// OUT/runs/<configuration key>/map_<index>.csv, the index in at least three digits
// (map_007.csv). A file is written whole or not at all, so a study that was killed resumes from
// the runs whose files exist.
//
//   const RunStore store(config.out_dir);
//   if (!store.Has(spec.Key(), map, steps)) {
//     BIONIC_RETURN_IF_ERROR(store.Write(spec.Key(), map, result));   // after SimulateRun
//   }
//   StatusOr<std::vector<StepMetrics>> steps = store.Read(spec.Key(), map);   // the report
//
// Only the per-step metrics are kept (RunResult::steps), as numbers to 12 significant digits;
// a run's totals and timing are not. The store holds no state beyond the directory, so several
// processes (shards of one study) may share it as long as they write different runs.
#pragma once

#include <string>
#include <vector>

#include "core/status.h"
#include "study/simulation.h"

namespace bionic::study {

class RunStore {
 public:
  // The study's output directory (StudyConfig::out_dir); nothing is touched until a Write.
  explicit RunStore(std::string out_dir) : out_dir_(std::move(out_dir)) {}

  // The file of run (`key`, `map`). `key` is RunSpec::Key(), safe as a folder name.
  std::string PathFor(const std::string& key, int map) const;
  // True when the run's file reads back with exactly `expected_steps` steps; a missing or
  // unreadable file, or one with another number of steps, means the run must be done (again).
  bool Has(const std::string& key, int map, int expected_steps) const;
  // Writes the run's steps, replacing any earlier file, through a temporary and a rename.
  // kUnavailable when the folder cannot be made; else what WriteFileAtomically returns.
  Status Write(const std::string& key, int map, const RunResult& result) const;
  // The steps of a stored run, in file order. kNotFound when there is no file; the CSV reader's
  // error when a column is missing or not a number.
  StatusOr<std::vector<StepMetrics>> Read(const std::string& key, int map) const;

 private:
  std::string out_dir_;
};

}  // namespace bionic::study
