#include "geostat/live_kriging.h"

#include <cmath>

namespace bionic::geostat {
namespace {

EmpiricalVariogramOptions ResolveBins(const LiveKrigingOptions& options) {
  if (options.variogram.cutoff_m > 0.0) return options.variogram;
  EmpiricalVariogramOptions bins = EmpiricalVariogramOptions::ForDomain(options.grid.DiagonalM());
  bins.bins = options.variogram.bins;
  return bins;
}

}  // namespace

bool LiveKrigingOptions::IsValid(std::string* error) const {
  if (!grid.IsValid(error) || !fit.IsValid(error) || !kriging.IsValid(error)) return false;
  if (variogram.cutoff_m > 0.0 && !variogram.IsValid(error)) return false;
  if (multi_start_every < 1) {
    *error = "LiveKrigingOptions.multi_start_every must be at least 1";
    return false;
  }
  if (min_readings < 1) {
    *error = "LiveKrigingOptions.min_readings must be at least 1";
    return false;
  }
  if (!(rebuild_tolerance >= 0.0)) {
    *error = "LiveKrigingOptions.rebuild_tolerance must be ≥ 0";
    return false;
  }
  if (fixed_model && !fixed_model->IsValid(error)) return false;
  return true;
}

LiveKriging::LiveKriging(const LiveKrigingOptions& options)
    : options_(options), empirical_(ResolveBins(options)) {}

StatusOr<std::unique_ptr<LiveKriging>> LiveKriging::Create(const LiveKrigingOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) return Status::InvalidArgument(error);
  return std::unique_ptr<LiveKriging>(new LiveKriging(options));
}

VariogramFitSummary LiveKriging::Fit(size_t readings_before) {
  if (options_.fixed_model) {
    VariogramFitSummary fixed;
    fixed.model = *options_.fixed_model;
    fixed.fitted = false;
    fixed.converged = true;
    fixed.message = "fixed model";
    return fixed;
  }
  const VariogramModel* warm = last_fit_.fitted ? &last_fit_.model : nullptr;
  VariogramFitOptions fit = options_.fit;
  // Every multi_start_every-th reading, or the first fit after a batch passed one.
  const size_t every = static_cast<size_t>(options_.multi_start_every);
  fit.multi_start = warm == nullptr || readings_.size() / every != readings_before / every;
  VariogramFitSummary summary = FitVariogram(empirical_, fit, warm);
  // A range at its lower bound is the collapse onto a pure nugget; look further.
  if (summary.fitted && !fit.multi_start &&
      summary.model.range <= 2e-4 * empirical_.options().cutoff_m) {
    fit.multi_start = true;
    summary = FitVariogram(empirical_, fit, warm);
  }
  return summary;
}

void LiveKriging::RebuildEmpirical() {
  empirical_ = EmpiricalVariogram(ResolveBins(options_));
  for (const Reading& r : readings_) empirical_.Add(r.x_m, r.y_m, r.value);
}

bool LiveKriging::MovedBeyondTolerance(const VariogramModel& fitted) const {
  const double tol = options_.rebuild_tolerance;
  const VariogramModel& used = model_in_use_;
  if (fitted.type != used.type || fitted.shape != used.shape) return true;
  const double sill = used.sill();
  return std::abs(fitted.nugget - used.nugget) > tol * sill ||
         std::abs(fitted.psill - used.psill) > tol * sill ||
         std::abs(fitted.range - used.range) > tol * used.range;
}

StatusOr<LiveUpdate> LiveKriging::Add(const Reading& reading) { return AddAll({reading}); }

StatusOr<LiveUpdate> LiveKriging::AddAll(const std::vector<Reading>& readings) {
  for (const Reading& reading : readings) {
    if (!reading.IsFinite()) {
      return Status::InvalidArgument("a reading has a non-finite position or value");
    }
  }
  LiveUpdate update;
  if (readings.empty()) {
    update.ready = ready();
    update.fit = last_fit_;
    return update;
  }
  const size_t before = readings_.size();
  for (const Reading& reading : readings) {
    readings_.push_back(reading);
    empirical_.Add(reading.x_m, reading.y_m, reading.value);
  }

  const bool fit_now = engine_ == nullptr || options_.refit_every_reading;
  if (fit_now) {
    last_fit_ = Fit(before);
    if (!options_.fixed_model) ++fits_;
  }
  update.fit = last_fit_;

  if (static_cast<int>(readings_.size()) < options_.min_readings) return update;

  if (engine_ == nullptr) {
    auto engine =
        OrdinaryKriging::Create(options_.grid, last_fit_.model, readings_, options_.kriging);
    if (!engine.ok()) {
      readings_.resize(before);
      RebuildEmpirical();
      return engine.status();
    }
    engine_ = std::move(engine).value();
    model_in_use_ = last_fit_.model;
    update.ready = true;
    update.rebuilt = true;
    return update;
  }

  if (fit_now && MovedBeyondTolerance(last_fit_.model)) {
    // The maps are recomputed for the new model anyway: the readings join them in that
    // recompute, not one incremental update each first.
    const std::vector<Reading> added(readings_.begin() + static_cast<std::ptrdiff_t>(before),
                                     readings_.end());
    const size_t locations = engine_->locations();
    const Status status = engine_->AddAllWithModel(added, last_fit_.model);
    update.merged = engine_->locations() - locations < added.size();
    if (status.ok()) {
      model_in_use_ = last_fit_.model;
    } else {
      // The engine kept the model in use; the readings are in the maps either way.
      update.fit.message += " (not used: " + status.message() + ")";
    }
    update.rebuilt = true;
    update.ready = true;
    return update;
  }
  const std::vector<Reading> step(readings_.begin() + static_cast<std::ptrdiff_t>(before),
                                  readings_.end());
  size_t joined = 0;
  auto added = engine_->AddAll(step, &joined);
  if (!added.ok()) {
    // The engine has the readings before the one it rejected; forget that one (and the ones
    // after it) everywhere else too.
    readings_.resize(before + joined);
    RebuildEmpirical();
    return added.status();
  }
  update.merged = added->merged;
  update.rebuilt = added->recomputed;
  update.ready = true;
  return update;
}

}  // namespace bionic::geostat
