#include "geostat/live_kriging.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace bionic::geostat {
namespace {

EmpiricalVariogramOptions ResolveBins(const LiveKrigingOptions& options) {
  if (options.variogram.cutoff_m > 0.0) return options.variogram;
  EmpiricalVariogramOptions bins = EmpiricalVariogramOptions::ForDomain(options.grid.DiagonalM());
  bins.bins = options.variogram.bins;
  return bins;
}

}  // namespace

bool LocalKrigingSwitch::IsValid(std::string* error) const { return neighbourhood.IsValid(error); }

bool LocalKrigingSwitch::Local(size_t readings, size_t cells) const {
  if (from_readings > 0 && readings >= from_readings) return true;
  if (max_global_bytes == 0) return false;
  const double bytes = 8.0 * static_cast<double>(readings) *
                       (static_cast<double>(readings) + static_cast<double>(cells));
  return bytes > static_cast<double>(max_global_bytes);
}

size_t LocalKrigingSwitch::MostGlobalReadings(size_t cells) const {
  size_t most = from_readings > 0 ? from_readings - 1 : SIZE_MAX;
  if (max_global_bytes > 0) {
    // The positive root of 8·n·(n + cells) = max_global_bytes, then the integer either side.
    const double c = static_cast<double>(cells);
    const double root = 0.5 * (std::sqrt(c * c + 0.5 * static_cast<double>(max_global_bytes)) - c);
    size_t n = std::min(most, static_cast<size_t>(std::max(0.0, std::floor(root))));
    while (n > 0 && Local(n, cells)) --n;
    while (n < most && !Local(n + 1, cells)) ++n;
    most = n;
  }
  return most;
}

bool LiveKrigingOptions::IsValid(std::string* error) const {
  if (!grid.IsValid(error) || !fit.IsValid(error) || !kriging.IsValid(error)) return false;
  if (!local.IsValid(error)) return false;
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
  BIONIC_RETURN_IF_ERROR(CheckFinite(readings));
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

  const bool fit_now = !ready() || options_.refit_every_reading;
  if (fit_now) {
    last_fit_ = Fit(before);
    if (!options_.fixed_model) ++fits_;
  }
  update.fit = last_fit_;

  if (static_cast<int>(readings_.size()) < options_.min_readings) return update;

  const bool go_local = options_.local.Local(readings_.size(), options_.grid.cells());
  if (!ready()) {
    const Status status = CreateEngine(before);
    if (!status.ok()) return status;
    update.ready = true;
    update.rebuilt = true;
    return update;
  }
  if (global_ != nullptr && go_local) {
    // The switch, once: every reading into a moving neighbourhood, with the newest fit when it
    // moved (the maps are made anew either way). Should that fail, the session stays global.
    const VariogramModel model =
        fit_now && MovedBeyondTolerance(last_fit_.model) ? last_fit_.model : model_in_use_;
    auto local = LocalKriging::Create(options_.grid, model, readings_, options_.kriging,
                                      options_.local.neighbourhood);
    if (local.ok()) {
      rebuilds_ += global_->recomputes() + 1;
      global_.reset();
      local_ = std::move(local).value();
      model_in_use_ = model;
      update.ready = true;
      update.rebuilt = true;
      return update;
    }
    update.fit.message += " (still global: " + local.status().message() + ")";
  }
  if (local_ != nullptr) {
    StatusOr<LiveUpdate> local = AddToLocal(before, fit_now);
    if (local.ok()) local->fit = update.fit;
    return local;
  }

  if (fit_now && MovedBeyondTolerance(last_fit_.model)) {
    // The maps are recomputed for the new model anyway: the readings join them in that
    // recompute, not one incremental update each first.
    const std::vector<Reading> added(readings_.begin() + static_cast<std::ptrdiff_t>(before),
                                     readings_.end());
    const size_t locations = global_->locations();
    const Status status = global_->AddAllWithModel(added, last_fit_.model);
    update.merged = global_->locations() - locations < added.size();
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
  auto added = global_->AddAll(step, &joined);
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

Status LiveKriging::CreateEngine(size_t readings_before) {
  Status status = Status::Ok();
  if (options_.local.Local(readings_.size(), options_.grid.cells())) {
    auto engine = LocalKriging::Create(options_.grid, last_fit_.model, readings_, options_.kriging,
                                       options_.local.neighbourhood);
    if (engine.ok()) {
      local_ = std::move(engine).value();
    } else {
      status = engine.status();
    }
  } else {
    KrigingOptions kriging = options_.kriging;
    const size_t most = options_.local.MostGlobalReadings(options_.grid.cells());
    if (most != SIZE_MAX) kriging.max_grown_locations = most;
    auto engine = OrdinaryKriging::Create(options_.grid, last_fit_.model, readings_, kriging);
    if (engine.ok()) {
      global_ = std::move(engine).value();
    } else {
      status = engine.status();
    }
  }
  if (!status.ok()) {
    readings_.resize(readings_before);
    RebuildEmpirical();
    return status;
  }
  model_in_use_ = last_fit_.model;
  return Status::Ok();
}

StatusOr<LiveUpdate> LiveKriging::AddToLocal(size_t readings_before, bool fit_now) {
  LiveUpdate update;
  update.ready = true;
  const std::vector<Reading> added(readings_.begin() + static_cast<std::ptrdiff_t>(readings_before),
                                   readings_.end());
  if (fit_now && MovedBeyondTolerance(last_fit_.model)) {
    const size_t locations = local_->locations();
    const Status status = local_->AddAllWithModel(added, last_fit_.model);
    update.merged = local_->locations() - locations < added.size();
    ++rebuilds_;
    update.rebuilt = true;
    if (status.ok()) {
      model_in_use_ = last_fit_.model;
    } else {
      update.fit.message += " (not used: " + status.message() + ")";
    }
    return update;
  }
  // A reading the engine took stays in it even when some cell's system fails: the maps of the
  // other cells are right, and the next rebuild tries that cell again.
  auto step = local_->AddAll(added);
  if (!step.ok()) return step.status();
  update.merged = step->merged;
  return update;
}

const std::vector<double>& LiveKriging::estimate() const {
  return local_ ? local_->estimate() : global_->estimate();
}

const std::vector<double>& LiveKriging::variance() const {
  return local_ ? local_->variance() : global_->variance();
}

size_t LiveKriging::locations() const {
  if (local_) return local_->locations();
  return global_ ? global_->locations() : 0;
}

size_t LiveKriging::MemoryBytes() const {
  size_t bytes = readings_.capacity() * sizeof(Reading) + empirical_.MemoryBytes();
  if (local_) bytes += local_->MemoryBytes();
  if (global_) bytes += global_->MemoryBytes();
  return bytes;
}

}  // namespace bionic::geostat
