// Kriging for a live session: readings arrive one at a time, the variogram is refitted after
// each, and the maps are rebuilt from scratch only when the fitted model has moved beyond a
// tolerance; otherwise the engine's incremental update carries them forward.
//
// Small sessions are kriged from every reading (OrdinaryKriging, exact to the last bit of the
// study's runs); from a number of readings, or as soon as the global engine would outgrow its
// memory budget, the session switches once to a moving neighbourhood (LocalKriging), whose
// cost and memory stay O(cells + readings).
#pragma once

#include <memory>
#include <optional>
#include <vector>

#include "geostat/empirical_variogram.h"
#include "geostat/local_kriging.h"
#include "geostat/neighbourhood_options.h"
#include "geostat/ordinary_kriging.h"
#include "geostat/variogram_fit.h"

namespace bionic::geostat {

struct LiveKrigingOptions {
  GridSpec grid;
  // Lag bins for the empirical variogram. Default (cutoff_m ≤ 0): gstat's rule applied to the
  // domain, a third of the grid's diagonal in 15 bins.
  EmpiricalVariogramOptions variogram{0.0, 15};
  VariogramFitOptions fit;
  KrigingOptions kriging;
  // The paper krigs "after the first three measurements".
  int min_readings = 3;
  // Refit after every reading (the paper's procedure). False keeps the first model.
  bool refit_every_reading = true;
  // Rebuild the maps only when the fitted model moved by more than this fraction: nugget and
  // partial sill relative to the sill in use, range relative to the range in use. 0 rebuilds
  // on every change. Small values track the fit closely; each rebuild costs O(n²·cells).
  double rebuild_tolerance = 0.05;
  // After every reading the fit is warm-started from the previous one; every this many
  // readings (and whenever the warm start collapses onto the range's lower bound) it also
  // tries its other starting points. 1 = always.
  int multi_start_every = 16;
  // A fixed model: no fitting at all (for example to compare with another tool).
  std::optional<VariogramModel> fixed_model;
  // When to krige in a moving neighbourhood.
  LocalKrigingSwitch local;

  bool IsValid(std::string* error) const;
};

struct LiveUpdate {
  bool ready = false;    // maps exist (at least min_readings readings)
  bool merged = false;   // a reading joined an existing location
  bool rebuilt = false;  // the maps were recomputed from scratch (or rescaled to a new sill)
  VariogramFitSummary fit;
};

class LiveKriging {
 public:
  static StatusOr<std::unique_ptr<LiveKriging>> Create(const LiveKrigingOptions& options);

  StatusOr<LiveUpdate> Add(const Reading& reading);
  // Adds the readings of one time step (Algorithm 1: every agent samples, then the map is
  // kriged once): the variogram is fitted once to all readings; if that fit moved beyond the
  // tolerance, the readings join the maps in their one recompute with it, otherwise each joins
  // them incrementally. With one reading this is Add. On the incremental path a reading the
  // engine rejects is forgotten and its error returned; the readings before it stay in, the ones
  // after it are not added. A step with a non-finite reading adds none of them.
  StatusOr<LiveUpdate> AddAll(const std::vector<Reading>& readings);

  bool ready() const { return global_ != nullptr || local_ != nullptr; }
  // Valid when ready().
  const std::vector<double>& estimate() const;
  const std::vector<double>& variance() const;
  // Locations after merging (0 before ready()).
  size_t locations() const;
  // True once the maps are kriged in a moving neighbourhood; its options then.
  bool local() const { return local_ != nullptr; }
  const NeighbourhoodOptions& neighbourhood() const { return options_.local.neighbourhood; }
  // Bytes the engine holds (0 before ready()), and the readings and their variogram pairs.
  size_t MemoryBytes() const;
  const VariogramModel& model_in_use() const { return model_in_use_; }
  const VariogramFitSummary& last_fit() const { return last_fit_; }
  size_t readings() const { return readings_.size(); }
  const LiveKrigingOptions& options() const { return options_; }
  // Full recomputations of the maps (model changes beyond a rescale, jitter escalation).
  size_t rebuilds() const { return rebuilds_ + (global_ ? global_->recomputes() : 0); }
  // Variogram fits so far: one per Add or AddAll that refits (none with a fixed model).
  size_t fits() const { return fits_; }

 private:
  explicit LiveKriging(const LiveKrigingOptions& options);
  // readings_before: how many readings the previous fit saw.
  VariogramFitSummary Fit(size_t readings_before);
  bool MovedBeyondTolerance(const VariogramModel& fitted) const;
  void RebuildEmpirical();
  // Makes the engine from every reading with the newest fit: local or global by the switch.
  Status CreateEngine(size_t readings_before);
  StatusOr<LiveUpdate> AddToLocal(size_t readings_before, bool fit_now);

  LiveKrigingOptions options_;
  EmpiricalVariogram empirical_;
  std::vector<Reading> readings_;
  std::unique_ptr<OrdinaryKriging> global_;
  std::unique_ptr<LocalKriging> local_;
  size_t rebuilds_ = 0;  // full rebuilds outside the global engine's own count
  VariogramModel model_in_use_;
  VariogramFitSummary last_fit_;
  size_t fits_ = 0;
};

}  // namespace bionic::geostat
