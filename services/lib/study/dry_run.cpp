#include "study/dry_run.h"

#include <time.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <map>
#include <mutex>
#include <set>
#include <thread>

#include "core/options_check.h"
#include "core/parallel.h"
#include "fields/obstacles.h"
#include "study/study_runner.h"

namespace bionic::study {
namespace {

// CPU time of the calling thread: a sampled run is timed by what it costs, not by how busy
// the machine is while it runs.
double ThreadCpuSeconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

struct Sample {
  size_t block = 0;
  RunRef run;
  double cpu_s = 0.0;
};

}  // namespace

StatusOr<DryRunEstimate> EstimateStudy(const StudyConfig& config, const DryRunOptions& options) {
  if (std::string error; !options.IsValid(&error)) return Status::InvalidArgument(error);
  std::string error;
  if (!config.IsValid(&error)) return Status::InvalidArgument(error);
  if (options.sample_runs < 1) return Status::InvalidArgument("--sample must be at least 1");
  BIONIC_RETURN_IF_ERROR(CheckFingerprint(config));

  DryRunEstimate e;
  const size_t configs = config.runs.size();
  const size_t maps = static_cast<size_t>(config.maps);
  e.configurations = configs;
  e.maps = config.maps;
  e.runs = configs * maps;

  // Blocks of consecutive configurations, each timed by its own sample runs.
  const size_t wanted = static_cast<size_t>(options.sample_runs);
  const size_t blocks = std::min(configs, wanted);
  const size_t per_block = std::min(maps, std::max<size_t>(1, wanted / blocks));
  std::vector<size_t> block_of(configs);
  std::vector<Sample> samples;
  for (size_t b = 0; b < blocks; ++b) {
    const size_t first = b * configs / blocks, last = (b + 1) * configs / blocks;
    for (size_t c = first; c < last; ++c) block_of[c] = b;
    const size_t middle = (first + last - 1) / 2;
    for (size_t j = 0; j < per_block; ++j) {
      samples.push_back({b, {middle, static_cast<int>((b + j * blocks) % maps)}, 0.0});
    }
  }

  std::map<std::string, fields::ObstacleMask> masks;
  for (const Sample& s : samples) {
    const std::string& name = config.runs[s.run.config].obstacles;
    if (masks.count(name)) continue;
    StatusOr<fields::ObstacleMask> mask =
        fields::ObstaclesFromSpec(name, config.width, config.height);
    if (!mask.ok()) return mask.status();
    masks.emplace(name, std::move(mask).value());
  }
  std::map<int, fields::Field> truths;
  double map_cpu = 0.0;
  for (const Sample& s : samples) {
    if (truths.count(s.run.map)) continue;
    const double before = ThreadCpuSeconds();
    StatusOr<fields::Field> field = StudyMap(config, s.run.map);
    if (!field.ok()) return field.status();
    map_cpu += ThreadCpuSeconds() - before;
    truths.emplace(s.run.map, std::move(field).value());
  }
  e.map_cpu_s = map_cpu / static_cast<double>(truths.size());

  const auto start = std::chrono::steady_clock::now();
  std::atomic<size_t> next{0};
  std::mutex mutex;
  Status failure;
  auto worker = [&] {
    for (size_t i = next.fetch_add(1); i < samples.size(); i = next.fetch_add(1)) {
      Sample& s = samples[i];
      const RunSpec& spec = config.runs[s.run.config];
      const double before = ThreadCpuSeconds();
      StatusOr<RunResult> result =
          SimulateRun(spec, truths.at(s.run.map), masks.at(spec.obstacles), config.simulation,
                      RunSeed(config, s.run.map), MilestoneSink());
      s.cpu_s = ThreadCpuSeconds() - before;
      if (!result.ok()) {
        std::lock_guard<std::mutex> lock(mutex);
        if (failure.ok()) failure = result.status().WithContext(spec.Key());
        return;
      }
    }
  };
  e.jobs = ResolveThreads(options.jobs > 0 ? options.jobs : config.jobs);
  std::vector<std::thread> threads;
  const size_t thread_count = std::min<size_t>(static_cast<size_t>(e.jobs), samples.size());
  for (size_t t = 1; t < thread_count; ++t) threads.emplace_back(worker);
  worker();
  for (std::thread& t : threads) t.join();
  if (!failure.ok()) return failure;
  e.sample_wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  std::vector<double> block_cost(blocks, 0.0);
  e.sampled = samples.size();
  e.run_cpu_min_s = samples.front().cpu_s;
  e.run_cpu_max_s = samples.front().cpu_s;
  for (const Sample& s : samples) {
    block_cost[s.block] += s.cpu_s / static_cast<double>(per_block);
    e.sample_cpu_s += s.cpu_s;
    e.run_cpu_min_s = std::min(e.run_cpu_min_s, s.cpu_s);
    e.run_cpu_max_s = std::max(e.run_cpu_max_s, s.cpu_s);
  }

  // Each run costs what its block's sample cost; each process makes the maps its runs use.
  auto cost_hours = [&](const std::vector<RunRef>& runs) {
    double seconds = 0.0;
    std::set<int> used;
    for (const RunRef& r : runs) {
      seconds += block_cost[block_of[r.config]];
      used.insert(r.map);
    }
    return (seconds + e.map_cpu_s * static_cast<double>(used.size())) / 3600.0;
  };
  const std::vector<RunRef> all = StudyRuns(config);
  const std::vector<RunRef> missing = MissingRuns(config, all);
  e.missing = missing.size();
  e.study_cpu_h = cost_hours(all);
  e.missing_cpu_h = cost_hours(missing);
  const std::vector<RunRef> shard = ShardRuns(config, options.shard);
  const std::vector<RunRef> shard_missing = MissingRuns(config, shard);
  e.shard_runs = shard.size();
  e.shard_missing = shard_missing.size();
  e.shard_missing_cpu_h = cost_hours(shard_missing);
  return e;
}

std::string FormatEstimate(const DryRunEstimate& e, const Shard& shard) {
  std::string out;
  char line[256];
  std::snprintf(line, sizeof line,
                "runs: %zu configurations × %d maps = %zu runs; %zu not yet run\n",
                e.configurations, e.maps, e.runs, e.missing);
  out += line;
  std::snprintf(line, sizeof line,
                "timing sample: %zu runs, %.1f CPU-s (%.2f CPU-s a run, %.2f–%.2f), %.1f s wall "
                "on %d threads; a map takes %.3f CPU-s to make\n",
                e.sampled, e.sample_cpu_s, e.sample_cpu_s / static_cast<double>(e.sampled),
                e.run_cpu_min_s, e.run_cpu_max_s, e.sample_wall_s, e.jobs, e.map_cpu_s);
  out += line;
  std::snprintf(line, sizeof line,
                "estimate: %.2f CPU-hours for the whole study, %.2f CPU-hours for the runs not "
                "yet run (about %.2f h on %d cores like these)\n",
                e.study_cpu_h, e.missing_cpu_h, e.missing_cpu_h / e.jobs, e.jobs);
  out += line;
  if (!shard.IsWhole()) {
    std::snprintf(line, sizeof line,
                  "shard %s: %zu runs, %zu not yet run, %.2f CPU-hours (about %.2f h on %d "
                  "cores)\n",
                  shard.ToString().c_str(), e.shard_runs, e.shard_missing, e.shard_missing_cpu_h,
                  e.shard_missing_cpu_h / e.jobs, e.jobs);
    out += line;
  }
  return out;
}

bool DryRunOptions::IsValid(std::string* error) const {
  return OptionsCheck("DryRunOptions", error)
      .Range("sample_runs", sample_runs, 1, 100000)
      .AtLeast("jobs", jobs, 0)
      .ok();
}

}  // namespace bionic::study
