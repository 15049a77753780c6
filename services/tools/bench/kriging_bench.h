// The kriging benchmark behind `bionic bench kriging`: timings of the operations a live
// session performs, on synthetic data with a fixed seed. It prints figures; it asserts nothing.
#pragma once

#include <ostream>
#include <string>
#include <vector>

#include "core/grid.h"
#include "core/status.h"
#include "geostat/variogram_model.h"

namespace bionic::bench {

struct KrigingBenchOptions {
  GridSpec grid{0.0, 0.0, 1.0, 100, 100};
  std::vector<int> sizes = {200, 800, 1600};  // numbers of readings
  int session_readings = 1600;                // the live session runs 3 → this many (0: none)
  int repeats = 3;                            // timings are the median of this many runs
  int threads = 0;                            // 0: one per hardware thread
  uint32_t seed = 1;
  // The model fitted. Spherical is 0 beyond its range, which the engine exploits; the others
  // are never 0, so they show the cost without that.
  geostat::ModelType model = geostat::ModelType::kSpherical;
  std::string dump_dir;  // when set, writes the benchmark's points for the gstat reference

  // Whether the options can be used; otherwise false, with "KrigingBenchOptions.<field> …" in
  // *error.
  bool IsValid(std::string* error) const;
};

Status RunKrigingBench(const KrigingBenchOptions& options, std::ostream& out);

}  // namespace bionic::bench
