#include "study/run_plan.h"

#include <cerrno>
#include <cstdlib>

#include "study/run_store.h"

namespace bionic::study {

std::string Shard::ToString() const { return std::to_string(index) + "/" + std::to_string(count); }

StatusOr<Shard> ParseShard(const std::string& text) {
  const Status bad =
      Status::InvalidArgument("--shard '" + text + "' must be I/N with 0 ≤ I < N (e.g. 3/16)");
  const size_t slash = text.find('/');
  if (slash == std::string::npos || slash == 0 || slash + 1 == text.size()) return bad;
  auto number = [](const std::string& s, long* value) {
    if (s.empty() || s.find_first_not_of("0123456789") != std::string::npos) return false;
    errno = 0;
    *value = std::strtol(s.c_str(), nullptr, 10);
    return errno == 0 && *value >= 0 && *value <= 1000000;
  };
  long index = 0, count = 0;
  if (!number(text.substr(0, slash), &index) || !number(text.substr(slash + 1), &count) ||
      count < 1 || index >= count) {
    return bad;
  }
  return Shard{static_cast<int>(index), static_cast<int>(count)};
}

std::vector<RunRef> StudyRuns(const StudyConfig& config) {
  std::vector<RunRef> runs;
  runs.reserve(config.runs.size() * static_cast<size_t>(config.maps));
  for (size_t c = 0; c < config.runs.size(); ++c) {
    for (int m = 0; m < config.maps; ++m) runs.push_back({c, m});
  }
  return runs;
}

std::vector<RunRef> ShardRuns(const StudyConfig& config, const Shard& shard) {
  const std::vector<RunRef> all = StudyRuns(config);
  std::vector<RunRef> mine;
  const size_t count = static_cast<size_t>(shard.count);
  for (size_t k = static_cast<size_t>(shard.index); k < all.size(); k += count) {
    mine.push_back(all[k]);
  }
  return mine;
}

int RunSteps(const StudyConfig& config, const RunSpec& spec) {
  return config.simulation.total_steps / spec.agents;
}

std::vector<RunRef> MissingRuns(const StudyConfig& config, const std::vector<RunRef>& runs) {
  const RunStore store(config.out_dir);
  std::vector<RunRef> missing;
  for (const RunRef& r : runs) {
    const RunSpec& spec = config.runs[r.config];
    if (!store.Has(spec.Key(), r.map, RunSteps(config, spec))) missing.push_back(r);
  }
  return missing;
}

std::vector<RunRef> MissingRuns(const StudyConfig& config) {
  return MissingRuns(config, StudyRuns(config));
}

}  // namespace bionic::study
