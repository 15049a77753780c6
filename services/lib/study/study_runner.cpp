#include "study/study_runner.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <thread>

#include "core/atomic_file.h"
#include "core/parallel.h"
#include "core/random.h"
#include "fields/obstacles.h"
#include "study/run_store.h"

namespace bionic::study {

namespace fs = std::filesystem;

StatusOr<fields::Field> StudyMap(const StudyConfig& config, int index) {
  const fields::FbmOptions options = config.FieldOptions();
  const uint64_t seed = Random::Derive(config.seed, static_cast<uint64_t>(index));
  StatusOr<fields::Field> field = fields::FractionalBrownianField(options, seed);
  if (!field.ok() || config.map_transform != "scurve") return field;
  Random random(Random::Derive(seed, 0xC0FFEE));
  const double threshold = 0.2 + 0.6 * random.Uniform();
  const double power = std::exp(std::log(0.5) + (std::log(8.0) - std::log(0.5)) * random.Uniform());
  BIONIC_RETURN_IF_ERROR(fields::ApplySCurve(threshold, power, &*field));
  return field;
}

namespace {

Status WriteDump(const std::string& dir, const std::string& key, int map, int percent,
                 const fields::Field& truth, const std::vector<double>& estimate) {
  const fs::path folder = fs::path(dir) / key;
  std::error_code ec;
  fs::create_directories(folder, ec);
  if (ec) return Status::Unavailable("cannot create " + folder.string());
  char name[64];
  std::snprintf(name, sizeof name, "map_%03d_t%03d.csv", map, percent);
  std::string csv = "x,y,truth,estimate\n";
  char line[128];
  for (int r = 0; r < truth.height; ++r) {
    for (int c = 0; c < truth.width; ++c) {
      const size_t g = static_cast<size_t>(r) * truth.width + c;
      std::snprintf(line, sizeof line, "%.1f,%.1f,%.17g,%.17g\n", c + 0.5, r + 0.5, truth.values[g],
                    estimate[g]);
      csv += line;
    }
  }
  return WriteFileAtomically((folder / name).string(), csv);
}

bool SameStudyRecorded(const fs::path& path, const nlohmann::json& fingerprint, Status* status) {
  if (!fs::exists(path)) return false;
  std::ifstream in(path);
  const nlohmann::json existing = nlohmann::json::parse(in, nullptr, false);
  if (existing.is_discarded() || !existing.contains("fingerprint")) return false;
  if (existing.at("fingerprint") != fingerprint) {
    *status = Status::FailedPrecondition(path.parent_path().string() +
                                         " holds the results of a different study (see its "
                                         "study.json); use another --out or delete it");
  }
  return true;
}

Status CheckOrRecordFingerprint(const StudyConfig& config) {
  std::error_code ec;
  fs::create_directories(config.out_dir, ec);
  if (ec) return Status::Unavailable("cannot create " + config.out_dir);
  const fs::path path = fs::path(config.out_dir) / "study.json";
  const nlohmann::json fingerprint = config.Fingerprint();
  Status status;
  // Shards of one study start together on a shared folder: the record is written once, not by
  // every one of them.
  if (SameStudyRecorded(path, fingerprint, &status)) return status;
  nlohmann::json record = {{"fingerprint", fingerprint}, {"config", config.ToJson()}};
  return WriteFileAtomically(path.string(), record.dump(2) + "\n");
}

}  // namespace

uint64_t RunSeed(const StudyConfig& config, int map) {
  return Random::Derive(config.seed, 1000003ULL * (static_cast<uint64_t>(map) + 1));
}

Status CheckFingerprint(const StudyConfig& config) {
  Status status;
  SameStudyRecorded(fs::path(config.out_dir) / "study.json", config.Fingerprint(), &status);
  return status;
}

std::string FormatProgress(const StudyProgress& p) {
  const int width = 30;
  const double fraction = p.total == 0 ? 1.0 : static_cast<double>(p.done) / p.total;
  const int filled = static_cast<int>(fraction * width);
  auto clock = [](double s) {
    char buffer[32];
    const long t = static_cast<long>(s + 0.5);
    if (t >= 3600) {
      std::snprintf(buffer, sizeof buffer, "%ldh%02ldm", t / 3600, (t / 60) % 60);
    } else {
      std::snprintf(buffer, sizeof buffer, "%ldm%02lds", t / 60, t % 60);
    }
    return std::string(buffer);
  };
  char line[160];
  std::snprintf(line, sizeof line, "[%s%s] %zu/%zu %3.0f%%  %s elapsed, ETA %s",
                std::string(filled, '#').c_str(), std::string(width - filled, '.').c_str(), p.done,
                p.total, 100.0 * fraction, clock(p.elapsed_s).c_str(),
                p.done == p.total ? "0m00s" : (p.done > p.resumed ? clock(p.eta_s).c_str() : "?"));
  return line;
}

namespace {

// The obstacle mask of each obstacle set the study's runs use, made once per set.
StatusOr<std::map<std::string, fields::ObstacleMask>> ObstacleMasks(const StudyConfig& config) {
  std::map<std::string, fields::ObstacleMask> masks;
  for (const RunSpec& r : config.runs) {
    if (masks.count(r.obstacles)) continue;
    StatusOr<fields::ObstacleMask> mask =
        fields::ObstaclesFromSpec(r.obstacles, config.width, config.height);
    if (!mask.ok()) return mask.status();
    masks.emplace(r.obstacles, std::move(mask).value());
  }
  return masks;
}

// Study map `map` into *field, and what the report says of it in fields/map_NNN.json, kept so
// that the report need not regenerate the fields. *field is set even when that file could not
// be written (the Status then says so).
Status GenerateMap(const StudyConfig& config, int map, std::unique_ptr<fields::Field>* field) {
  StatusOr<fields::Field> made = StudyMap(config, map);
  if (!made.ok()) return made.status();
  char name[32];
  std::snprintf(name, sizeof name, "map_%03d.json", map);
  const fs::path folder = fs::path(config.out_dir) / "fields";
  std::error_code ec;
  fs::create_directories(folder, ec);
  const nlohmann::json facts = {{"trend_share", fields::PlanarTrendShare(*made)}};
  const Status written = WriteFileAtomically((folder / name).string(), facts.dump() + "\n");
  *field = std::make_unique<fields::Field>(std::move(made).value());
  return written;
}

}  // namespace

StatusOr<StudySummary> RunStudy(const StudyConfig& config,
                                const std::function<void(const StudyProgress&)>& progress) {
  return RunStudy(config, Shard{}, progress);
}

StatusOr<StudySummary> RunStudy(const StudyConfig& config, const Shard& shard,
                                const std::function<void(const StudyProgress&)>& progress) {
  std::string error;
  if (!config.IsValid(&error)) return Status::InvalidArgument(error);
  BIONIC_RETURN_IF_ERROR(CheckOrRecordFingerprint(config));
  const auto start = std::chrono::steady_clock::now();
  const RunStore store(config.out_dir);

  StatusOr<std::map<std::string, fields::ObstacleMask>> made_masks = ObstacleMasks(config);
  if (!made_masks.ok()) return made_masks.status();
  const std::map<std::string, fields::ObstacleMask> masks = std::move(made_masks).value();

  struct Task {
    size_t run;
    int map;
  };
  std::vector<Task> tasks;
  StudySummary summary;
  const std::vector<RunRef> mine = ShardRuns(config, shard);
  for (const RunRef& r : MissingRuns(config, mine)) tasks.push_back({r.config, r.map});
  summary.resumed = mine.size() - tasks.size();
  // Map by map, so that a map's field is made once and its runs follow one another.
  std::stable_sort(tasks.begin(), tasks.end(),
                   [](const Task& a, const Task& b) { return a.map < b.map; });
  const size_t total = mine.size();

  // Maps are generated on demand and kept: every configuration runs on the same fields.
  std::vector<std::unique_ptr<fields::Field>> fields_cache(static_cast<size_t>(config.maps));
  std::vector<std::once_flag> generated(static_cast<size_t>(config.maps));
  std::vector<Status> generation_status(static_cast<size_t>(config.maps));

  std::atomic<size_t> next{0}, done{0};
  std::mutex mutex;
  Status failure;
  double run_seconds = 0.0;
  auto report = [&] {
    if (!progress) return;
    StudyProgress p;
    p.done = done.load() + summary.resumed;
    p.total = total;
    p.resumed = summary.resumed;
    p.elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const size_t fresh = done.load();
    p.eta_s = fresh > 0 ? p.elapsed_s / fresh * (tasks.size() - fresh) : 0.0;
    progress(p);
  };
  report();
  auto worker = [&] {
    for (;;) {
      const size_t t = next.fetch_add(1);
      if (t >= tasks.size()) return;
      {
        std::lock_guard<std::mutex> lock(mutex);
        if (!failure.ok()) return;
      }
      const Task task = tasks[t];
      const RunSpec& spec = config.runs[task.run];
      std::call_once(generated[task.map], [&] {
        generation_status[task.map] = GenerateMap(config, task.map, &fields_cache[task.map]);
      });
      Status status = generation_status[task.map];
      if (status.ok()) {
        const fields::Field& truth = *fields_cache[task.map];
        const std::string key = spec.Key();
        MilestoneSink sink;
        if (!config.dump_dir.empty()) {
          sink = [&](int percent, int, const std::vector<double>& estimate) {
            const Status s = WriteDump(config.dump_dir, key, task.map, percent, truth, estimate);
            if (!s.ok()) {
              std::lock_guard<std::mutex> lock(mutex);
              if (failure.ok()) failure = s;
            }
          };
        }
        const uint64_t run_seed = RunSeed(config, task.map);
        StatusOr<RunResult> result =
            SimulateRun(spec, truth, masks.at(spec.obstacles), config.simulation, run_seed, sink);
        if (result.ok()) {
          status = store.Write(key, task.map, *result);
          std::lock_guard<std::mutex> lock(mutex);
          run_seconds += result->seconds;
        } else {
          status = result.status().WithContext(key + " map " + std::to_string(task.map));
        }
      }
      if (!status.ok()) {
        std::lock_guard<std::mutex> lock(mutex);
        if (failure.ok()) failure = status;
        return;
      }
      done.fetch_add(1);
      std::lock_guard<std::mutex> lock(mutex);
      report();
    }
  };
  const int jobs = ResolveThreads(config.jobs);
  std::vector<std::thread> threads;
  for (int j = 1; j < jobs; ++j) threads.emplace_back(worker);
  worker();
  for (std::thread& t : threads) t.join();
  if (!failure.ok()) return failure;
  summary.runs = tasks.size();
  summary.run_cpu_s = run_seconds;
  summary.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return summary;
}

}  // namespace bionic::study
