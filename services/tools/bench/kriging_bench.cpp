#include "bench/kriging_bench.h"

#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <random>

#include "core/parallel.h"
#include "geostat/empirical_variogram.h"
#include "geostat/live_kriging.h"
#include "geostat/ordinary_kriging.h"
#include "geostat/variogram_fit.h"

namespace bionic::bench {
namespace {

using Clock = std::chrono::steady_clock;

double Seconds(Clock::time_point since) {
  return std::chrono::duration<double>(Clock::now() - since).count();
}

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

double PeakRssMb() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return usage.ru_maxrss / 1024.0;
}

// A smooth field with small-scale noise, sampled at uniformly random places in the grid:
// anywhere (as GPS positions are), or at distinct cell centres (as simulated agents sample).
std::vector<geostat::Reading> SyntheticReadings(const GridSpec& grid, int n, uint32_t seed,
                                                bool at_cell_centres) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> ux(grid.origin_x_m, grid.origin_x_m + grid.WidthM());
  std::uniform_real_distribution<double> uy(grid.origin_y_m, grid.origin_y_m + grid.HeightM());
  std::normal_distribution<double> noise(0.0, 0.01);
  std::vector<size_t> cells(grid.cells());
  for (size_t g = 0; g < cells.size(); ++g) cells[g] = g;
  std::shuffle(cells.begin(), cells.end(), rng);
  std::vector<geostat::Reading> out;
  out.reserve(n);
  for (int i = 0; i < n; ++i) {
    double x = ux(rng), y = uy(rng);
    if (at_cell_centres) {
      const size_t g = cells[static_cast<size_t>(i) % cells.size()];
      x = grid.CentreX(grid.ColOf(g));
      y = grid.CentreY(grid.RowOf(g));
    }
    const double value = 0.3 + 0.1 * std::sin(x / 17.0) * std::cos(y / 11.0) +
                         0.05 * std::sin((x + y) / 7.0) + noise(rng);
    out.push_back({x, y, value});
  }
  return out;
}

char* Format(char* buffer, size_t size, const char* format, double v) {
  std::snprintf(buffer, size, format, v);
  return buffer;
}

}  // namespace

namespace {

Status RunOneKind(const KrigingBenchOptions& options, bool at_cell_centres, std::ostream& out) {
  geostat::KrigingOptions kriging;
  kriging.threads = options.threads;
  const int max_n = std::max(options.session_readings,
                             *std::max_element(options.sizes.begin(), options.sizes.end()));
  // One pool of readings; each size uses a prefix, and the extra readings are the points added.
  const std::vector<geostat::Reading> pool =
      SyntheticReadings(options.grid, max_n + 64, options.seed, at_cell_centres);
  const char* kind = at_cell_centres ? "cell-centre" : "free-position";

  out << "\n"
      << kind << " readings"
      << (at_cell_centres ? " (simulated agents; covariances from the cell-offset table)"
                          : " (GPS; covariances stored per reading)")
      << "\n       n   full recompute   add one point   variogram fit   engine memory   peak RSS\n";
  char b1[32], b2[32], b3[32], b4[32], b5[32];
  for (int n : options.sizes) {
    const std::vector<geostat::Reading> readings(pool.begin(), pool.begin() + n);
    geostat::EmpiricalVariogram empirical(
        geostat::EmpiricalVariogramOptions::ForDomain(options.grid.DiagonalM()));
    for (const auto& r : readings) empirical.Add(r.x_m, r.y_m, r.value);
    std::vector<double> fit_times;
    geostat::VariogramFitSummary fit;
    for (int k = 0; k < std::max(5, options.repeats); ++k) {
      const auto start = Clock::now();
      geostat::VariogramFitOptions fit_options;
      fit_options.model = options.model;
      fit = geostat::FitVariogram(empirical, fit_options);
      fit_times.push_back(Seconds(start));
    }
    std::vector<double> full_times, add_times;
    size_t memory = 0;
    for (int k = 0; k < options.repeats; ++k) {
      const auto start = Clock::now();
      auto engine = geostat::OrdinaryKriging::Create(options.grid, fit.model, readings, kriging);
      full_times.push_back(Seconds(start));
      if (!engine.ok()) return engine.status();
      // Adding distinct new points to the same engine, one at a time.
      for (int a = 0; a < 5; ++a) {
        const auto add_start = Clock::now();
        auto added = (*engine)->Add(pool[max_n + (k * 5 + a) % 64]);
        add_times.push_back(Seconds(add_start));
        if (!added.ok()) return added.status();
      }
      memory = (*engine)->MemoryBytes();
    }
    out << std::string(8 - std::min<size_t>(8, std::to_string(n).size()), ' ') << n
        << Format(b1, sizeof b1, "%14.1f ms", 1e3 * Median(full_times))
        << Format(b2, sizeof b2, "%13.2f ms", 1e3 * Median(add_times))
        << Format(b3, sizeof b3, "%13.3f ms", 1e3 * Median(fit_times))
        << Format(b4, sizeof b4, "%13.1f MB", memory / 1048576.0)
        << Format(b5, sizeof b5, "%8.0f MB", PeakRssMb()) << "\n";
    if (!options.dump_dir.empty()) {
      const std::string stem = options.dump_dir + "/" + kind + "_" + std::to_string(n);
      std::ofstream csv(stem + ".csv");
      csv << "x,y,value\n";
      csv.precision(17);
      for (const auto& r : readings) csv << r.x_m << ',' << r.y_m << ',' << r.value << '\n';
      std::ofstream model(stem + ".model");
      model.precision(17);
      model << fit.model.nugget << ' ' << fit.model.psill << ' ' << fit.model.range << '\n';
    }
  }

  if (options.session_readings >= 3) {
    geostat::LiveKrigingOptions live_options;
    live_options.grid = options.grid;
    live_options.kriging = kriging;
    live_options.fit.model = options.model;
    auto live = geostat::LiveKriging::Create(live_options);
    if (!live.ok()) return live.status();
    std::vector<double> per_reading;
    int switched_at = 0;
    const auto start = Clock::now();
    for (int i = 0; i < options.session_readings; ++i) {
      const auto step = Clock::now();
      auto update = (*live)->Add(pool[i]);
      if (!update.ok()) return update.status();
      per_reading.push_back(Seconds(step));
      if (switched_at == 0 && (*live)->local()) switched_at = i + 1;
    }
    const double total = Seconds(start);
    std::sort(per_reading.begin(), per_reading.end());
    const auto pct = [&](double p) {
      return 1e3 * per_reading[static_cast<size_t>(p * (per_reading.size() - 1))];
    };
    out << "live session, 1 -> " << options.session_readings
        << " readings, variogram refitted after every reading: "
        << Format(b1, sizeof b1, "%.2f s", total) << " (per reading p50 "
        << Format(b2, sizeof b2, "%.2f ms", pct(0.5)) << ", p95 "
        << Format(b3, sizeof b3, "%.2f ms", pct(0.95)) << ", slowest "
        << Format(b4, sizeof b4, "%.0f ms", pct(1.0)) << "; " << (*live)->rebuilds()
        << " full recomputes; "
        << (switched_at > 0 ? "moving neighbourhood from reading " + std::to_string(switched_at)
                            : std::string("global throughout"))
        << "; " << Format(b5, sizeof b5, "%.0f MB", (*live)->MemoryBytes() / 1048576.0)
        << " held; final model " << (*live)->model_in_use().ToString() << ")\n";
  }
  return Status::Ok();
}

}  // namespace

Status RunKrigingBench(const KrigingBenchOptions& options, std::ostream& out) {
  if (std::string error; !options.IsValid(&error)) return Status::InvalidArgument(error);
  std::string error;
  if (!options.grid.IsValid(&error)) return Status::InvalidArgument(error);
  if (options.repeats < 1) return Status::InvalidArgument("--repeats must be at least 1");
  out << "kriging benchmark: " << options.grid.width << "x" << options.grid.height << " grid ("
      << options.grid.cells() << " cells of 1 m), " << geostat::ModelName(options.model)
      << " model, " << ResolveThreads(options.threads) << " threads, seed " << options.seed
      << ", median of " << options.repeats << "\n";
  BIONIC_RETURN_IF_ERROR(RunOneKind(options, /*at_cell_centres=*/false, out));
  BIONIC_RETURN_IF_ERROR(RunOneKind(options, /*at_cell_centres=*/true, out));
  char buffer[64];
  out << Format(buffer, sizeof buffer, "peak RSS of the benchmark %.0f MB", PeakRssMb()) << "\n";
  return Status::Ok();
}

}  // namespace bionic::bench
