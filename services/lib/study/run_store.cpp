#include "study/run_store.h"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/atomic_file.h"
#include "core/csv.h"

namespace bionic::study {

namespace fs = std::filesystem;

std::string RunStore::PathFor(const std::string& key, int map) const {
  char name[32];
  std::snprintf(name, sizeof name, "map_%03d.csv", map);
  return (fs::path(out_dir_) / "runs" / key / name).string();
}

bool RunStore::Has(const std::string& key, int map, int expected_steps) const {
  StatusOr<std::vector<StepMetrics>> steps = Read(key, map);
  return steps.ok() && static_cast<int>(steps->size()) == expected_steps;
}

Status RunStore::Write(const std::string& key, int map, const RunResult& result) const {
  const std::string path = PathFor(key, map);
  std::error_code ec;
  fs::create_directories(fs::path(path).parent_path(), ec);
  if (ec) return Status::Unavailable("cannot create " + fs::path(path).parent_path().string());
  std::ostringstream csv;
  csv << "step,cumulative,ca50,ca75,ca90,ca95,ca99,sse,duplicate_samples,revisits,shared_goals,"
         "detours,blocked\n";
  char line[320];
  for (const StepMetrics& s : result.steps) {
    const TeamEvents& e = s.events;
    std::snprintf(line, sizeof line, "%d,%d,%.12g,%.12g,%.12g,%.12g,%.12g,%.12g,%d,%d,%d,%d,%d\n",
                  s.step, s.cumulative, s.score.ca[0], s.score.ca[1], s.score.ca[2], s.score.ca[3],
                  s.score.ca[4], s.score.sse, e.duplicate_samples, e.revisits, e.shared_goals,
                  e.detours, e.blocked);
    csv << line;
  }
  return WriteFileAtomically(path, csv.str());
}

StatusOr<std::vector<StepMetrics>> RunStore::Read(const std::string& key, int map) const {
  const std::string path = PathFor(key, map);
  if (!fs::exists(path)) return Status::NotFound(path);
  StatusOr<CsvTable> table = ReadCsvFile(path);
  if (!table.ok()) return table.status();
  const char* names[] = {
      "step", "cumulative",        "ca50",     "ca75",         "ca90",    "ca95",   "ca99",
      "sse",  "duplicate_samples", "revisits", "shared_goals", "detours", "blocked"};
  std::vector<std::vector<double>> columns;
  for (const char* n : names) {
    StatusOr<std::vector<double>> c = table->Numbers(n);
    if (!c.ok()) return c.status();
    columns.push_back(std::move(c).value());
  }
  std::vector<StepMetrics> steps(columns[0].size());
  for (size_t i = 0; i < steps.size(); ++i) {
    steps[i].step = static_cast<int>(columns[0][i]);
    steps[i].cumulative = static_cast<int>(columns[1][i]);
    for (size_t k = 0; k < 5; ++k) steps[i].score.ca[k] = columns[2 + k][i];
    steps[i].score.sse = columns[7][i];
    TeamEvents& e = steps[i].events;
    e.duplicate_samples = static_cast<int>(columns[8][i]);
    e.revisits = static_cast<int>(columns[9][i]);
    e.shared_goals = static_cast<int>(columns[10][i]);
    e.detours = static_cast<int>(columns[11][i]);
    e.blocked = static_cast<int>(columns[12][i]);
  }
  return steps;
}

}  // namespace bionic::study
