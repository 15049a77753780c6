// OrdinaryKriging's face: its options, and its members handed to the engine
// (ordinary_kriging_internal.h, ordinary_kriging_engine.cpp).
#include "geostat/ordinary_kriging.h"

#include <cmath>

#include "geostat/ordinary_kriging_internal.h"

namespace bionic::geostat {

Status CheckFinite(const Reading& reading) {
  if (reading.IsFinite()) return Status::Ok();
  return Status::InvalidArgument("a reading has a non-finite position or value");
}

Status CheckFinite(const std::vector<Reading>& readings) {
  for (const Reading& r : readings) BIONIC_RETURN_IF_ERROR(CheckFinite(r));
  return Status::Ok();
}

bool KrigingOptions::IsValid(std::string* error) const {
  if (!(merge_distance_m >= 0.0) || !std::isfinite(merge_distance_m)) {
    *error = "KrigingOptions.merge_distance_m must be ≥ 0 metres";
    return false;
  }
  if (!(measurement_error_variance >= 0.0) || !std::isfinite(measurement_error_variance)) {
    *error = "KrigingOptions.measurement_error_variance must be ≥ 0";
    return false;
  }
  if (!(initial_jitter > 0.0) || !(max_jitter >= initial_jitter) || max_jitter > 1.0) {
    *error = "KrigingOptions.initial_jitter must be in (0, max_jitter], and max_jitter ≤ 1";
    return false;
  }
  if (threads < 0) {
    *error = "KrigingOptions.threads must be ≥ 0 (0: one per hardware thread)";
    return false;
  }
  if (block_cells < 1) {
    *error = "KrigingOptions.block_cells must be ≥ 1";
    return false;
  }
  if (reserve_locations > kMaxReservedLocations) {
    *error =
        "KrigingOptions.reserve_locations must be at most " + std::to_string(kMaxReservedLocations);
    return false;
  }
  return true;
}

OrdinaryKriging::OrdinaryKriging(std::unique_ptr<Engine> engine) : engine_(std::move(engine)) {}

OrdinaryKriging::~OrdinaryKriging() = default;

StatusOr<std::unique_ptr<OrdinaryKriging>> OrdinaryKriging::Create(
    const GridSpec& grid, const VariogramModel& model, const std::vector<Reading>& readings,
    const KrigingOptions& options) {
  auto engine = Engine::Create(grid, model, readings, options);
  if (!engine.ok()) return engine.status();
  return std::unique_ptr<OrdinaryKriging>(new OrdinaryKriging(std::move(engine).value()));
}

StatusOr<OrdinaryKriging::AddResult> OrdinaryKriging::Add(const Reading& reading) {
  return engine_->Add(reading);
}

StatusOr<OrdinaryKriging::AddResult> OrdinaryKriging::AddAll(const std::vector<Reading>& readings,
                                                             size_t* added) {
  return engine_->AddAll(readings, added);
}

Status OrdinaryKriging::SetModel(const VariogramModel& model) { return engine_->SetModel(model); }

Status OrdinaryKriging::AddAllWithModel(const std::vector<Reading>& readings,
                                        const VariogramModel& model) {
  return engine_->AddAllWithModel(readings, model);
}

Status OrdinaryKriging::Recompute() { return engine_->Recompute(); }

const std::vector<double>& OrdinaryKriging::estimate() const { return engine_->estimate(); }
const std::vector<double>& OrdinaryKriging::variance() const { return engine_->variance(); }

StatusOr<std::vector<Prediction>> OrdinaryKriging::Predict(
    const std::vector<TargetPoint>& targets) const {
  return engine_->Predict(targets);
}

std::vector<double> OrdinaryKriging::Weights(const TargetPoint& target) const {
  return engine_->Weights(target);
}

const GridSpec& OrdinaryKriging::grid() const { return engine_->grid(); }
const VariogramModel& OrdinaryKriging::model() const { return engine_->model(); }
const KrigingOptions& OrdinaryKriging::options() const { return engine_->options(); }
size_t OrdinaryKriging::locations() const { return engine_->locations(); }
size_t OrdinaryKriging::readings() const { return engine_->readings(); }
double OrdinaryKriging::jitter() const { return engine_->jitter(); }
size_t OrdinaryKriging::recomputes() const { return engine_->recomputes(); }
size_t OrdinaryKriging::explicit_locations() const { return engine_->explicit_locations(); }
size_t OrdinaryKriging::MemoryBytes() const { return engine_->MemoryBytes(); }

}  // namespace bionic::geostat
