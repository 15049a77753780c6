#include "geostat/local_kriging.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>

#include "core/parallel.h"
#include "geostat/model_fallback.h"
#include "geostat/neighbourhood_system.h"

namespace bionic::geostat {
namespace {

// Rows per worker chunk: a row is hundreds of cells, each a small system.
constexpr size_t kRowsPerChunk = 2;
// Two spans of a row closer than this many cells are walked as one: a walk's first cell costs
// a factorisation, a few times a cell reached by updates.
constexpr int kJoinGapCells = 4;

// The merge bucket of a coordinate: buckets of merge_distance_m, or the coordinate's own bits
// when only identical positions merge.
int64_t BucketOf(double v, double size) {
  if (size <= 0.0) {
    int64_t bits;
    std::memcpy(&bits, &v, sizeof bits);
    return bits;
  }
  const double b = std::floor(v / size);
  return static_cast<int64_t>(std::clamp(b, -1e9, 1e9));
}

int64_t BucketKey(int64_t bx, int64_t by) {
  // Splitmix-style mix of the two bucket numbers: collisions only share a list.
  uint64_t z = static_cast<uint64_t>(bx) * 0x9E3779B97F4A7C15ull ^ static_cast<uint64_t>(by);
  z = (z ^ (z >> 31)) * 0xBF58476D1CE4E5B9ull;
  return static_cast<int64_t>(z ^ (z >> 29));
}

}  // namespace

std::string KrigingMethodText(size_t nmax) {
  if (nmax == 0) return "global Ordinary Kriging (every reading)";
  return "moving neighbourhood (each cell from its " + std::to_string(nmax) + " nearest locations)";
}

bool NeighbourhoodOptions::IsValid(std::string* error) const {
  if (nmax < 1 || nmax > kMaxNeighbours) {
    *error = "NeighbourhoodOptions.nmax must be from 1 to " + std::to_string(kMaxNeighbours);
    return false;
  }
  if (!(maxdist_m > 0.0)) {
    *error = "NeighbourhoodOptions.maxdist_m must be > 0 metres (infinity: no limit)";
    return false;
  }
  return true;
}

LocalKriging::LocalKriging(const GridSpec& grid, const VariogramModel& model,
                           const KrigingOptions& options, const NeighbourhoodOptions& neighbourhood)
    : grid_(grid),
      model_(model),
      options_(options),
      neighbourhood_(neighbourhood),
      threads_(ResolveThreads(options.threads)),
      search_(std::make_unique<NeighbourSearch>(locs_.x, locs_.y)),
      estimate_(grid.cells(), 0.0),
      variance_(grid.cells(), 0.0),
      reach2_(grid.cells(), 0.0) {}

LocalKriging::~LocalKriging() = default;

StatusOr<std::unique_ptr<LocalKriging>> LocalKriging::Create(
    const GridSpec& grid, const VariogramModel& model, const std::vector<Reading>& readings,
    const KrigingOptions& options, const NeighbourhoodOptions& neighbourhood) {
  std::string error;
  if (!grid.IsValid(&error) || !model.IsValid(&error) || !options.IsValid(&error) ||
      !neighbourhood.IsValid(&error)) {
    return Status::InvalidArgument(error);
  }
  if (readings.empty()) return Status::InvalidArgument("kriging needs at least one reading");
  std::unique_ptr<LocalKriging> engine(new LocalKriging(grid, model, options, neighbourhood));
  for (const Reading& r : readings) {
    BIONIC_RETURN_IF_ERROR(CheckFinite(r));
    bool merged = false;
    engine->StoreReading(r, &merged);
  }
  engine->search_->Grow(engine->locs_.size());
  BIONIC_RETURN_IF_ERROR(engine->KrigeAll());
  return engine;
}

int LocalKriging::FindLocation(double x, double y) const {
  if (options_.duplicates != DuplicatePolicy::kMerge) return -1;
  const double size = options_.merge_distance_m;
  const double r2 = size * size;
  const int64_t bx = BucketOf(x, size), by = BucketOf(y, size);
  const int reach = size > 0.0 ? 1 : 0;
  int best = -1;
  for (int64_t i = bx - reach; i <= bx + reach; ++i) {
    for (int64_t j = by - reach; j <= by + reach; ++j) {
      const auto it = buckets_.find(BucketKey(i, j));
      if (it == buckets_.end()) continue;
      for (uint32_t k : it->second) {
        const double dx = locs_.x[k] - x, dy = locs_.y[k] - y;
        // The earliest location within reach, as the global engine's scan finds it.
        if (dx * dx + dy * dy <= r2 && (best < 0 || static_cast<int>(k) < best)) {
          best = static_cast<int>(k);
        }
      }
    }
  }
  return best;
}

size_t LocalKriging::StoreReading(const Reading& r, bool* merged) {
  ++readings_;
  const int existing = FindLocation(r.x_m, r.y_m);
  if (existing >= 0) {
    locs_.Merge(static_cast<size_t>(existing), r.value);
    *merged = true;
    return static_cast<size_t>(existing);
  }
  *merged = false;
  const size_t index = locs_.Append(r);
  if (options_.duplicates == DuplicatePolicy::kMerge) {
    const double size = options_.merge_distance_m;
    buckets_[BucketKey(BucketOf(r.x_m, size), BucketOf(r.y_m, size))].push_back(
        static_cast<uint32_t>(index));
  }
  return index;
}

Status LocalKriging::KrigeAll() {
  std::vector<RowSpan> spans;
  for (int row = 0; row < grid_.height; ++row) spans.push_back({row, 0, grid_.width});
  return KrigeSpans(spans);
}

Status LocalKriging::KrigeSpans(const std::vector<RowSpan>& spans) {
  const LocationCovariances covariances = Covariances();
  const size_t nmax = std::min(neighbourhood_.nmax, locs_.size());
  std::atomic<size_t> failed{0};
  ParallelFor(spans.size(), threads_, kRowsPerChunk, [&](size_t begin, size_t end) {
    NeighbourhoodSystem system(covariances, nmax);
    std::vector<Neighbour> neighbours;
    for (size_t s = begin; s < end; ++s) {
      const RowSpan& span = spans[s];
      // Each span starts afresh, so a cell's result does not depend on how rows are shared
      // among the threads.
      system.Clear();
      const double y = grid_.CentreY(span.row);
      for (int col = span.col_begin; col < span.col_end; ++col) {
        const size_t g = static_cast<size_t>(span.row) * static_cast<size_t>(grid_.width) +
                         static_cast<size_t>(col);
        const double x = grid_.CentreX(col);
        if (col == span.col_begin) {
          search_->Nearest(x, y, nmax, neighbourhood_.maxdist_m, &neighbours);
        } else {
          // The previous cell's neighbours are all within its farthest one's distance plus the
          // step from it (a little more, for rounding); with fewer than nmax of them, maxdist
          // bounds the search.
          const double bound =
              neighbours.size() == nmax
                  ? (std::sqrt(neighbours.back().distance2) + grid_.cell_size_m) * (1.0 + 1e-9)
                  : std::numeric_limits<double>::infinity();
          search_->NearestWithin(x, y, nmax, neighbourhood_.maxdist_m, bound, &neighbours);
        }
        reach2_[g] = neighbours.size() == neighbourhood_.nmax
                         ? neighbours.back().distance2
                         : std::numeric_limits<double>::infinity();
        if (neighbours.empty()) {
          estimate_[g] = variance_[g] = std::numeric_limits<double>::quiet_NaN();
          system.Clear();
          continue;
        }
        if (!system.MoveTo(neighbours)) {
          failed.fetch_add(1, std::memory_order_relaxed);
          estimate_[g] = variance_[g] = std::numeric_limits<double>::quiet_NaN();
          continue;
        }
        const Prediction p = system.At(x, y);
        estimate_[g] = p.estimate;
        variance_[g] = p.variance;
      }
    }
  });
  if (failed.load() > 0) {
    return Status::Internal("local kriging: " + std::to_string(failed.load()) +
                            " cells' neighbourhoods are not positive definite with " +
                            model_.ToString());
  }
  return Status::Ok();
}

double LocalKriging::ReachOfAnyCell2() const {
  double reach = 0.0;
  for (double r : reach2_) reach = std::max(reach, r);
  return std::min(reach, neighbourhood_.maxdist_m * neighbourhood_.maxdist_m);
}

void LocalKriging::MarkChangedCells(double px, double py, bool merged, double reach2,
                                    std::vector<RowSpan>* marks) const {
  const double max2 = neighbourhood_.maxdist_m * neighbourhood_.maxdist_m;
  // The rows and columns within reach of any cell's neighbourhood, then in each row the span
  // from the first to the last cell whose neighbourhood the location enters (a new location
  // loses ties to the older ones) or, merged, already belongs to.
  int row_begin = 0, row_end = grid_.height, col_begin = 0, col_end = grid_.width;
  if (std::isfinite(reach2)) {
    const double reach = std::sqrt(reach2);
    const auto clamp = [](double v, int n) {
      return static_cast<int>(std::clamp(v, 0.0, static_cast<double>(n)));
    };
    const double cell = grid_.cell_size_m;
    row_begin = clamp(std::floor((py - reach - grid_.origin_y_m) / cell), grid_.height);
    row_end = clamp(std::floor((py + reach - grid_.origin_y_m) / cell) + 1, grid_.height);
    col_begin = clamp(std::floor((px - reach - grid_.origin_x_m) / cell), grid_.width);
    col_end = clamp(std::floor((px + reach - grid_.origin_x_m) / cell) + 1, grid_.width);
  }
  for (int row = row_begin; row < row_end; ++row) {
    const double dy = grid_.CentreY(row) - py;
    const size_t first = static_cast<size_t>(row) * static_cast<size_t>(grid_.width);
    RowSpan span{row, -1, -1};
    for (int col = col_begin; col < col_end; ++col) {
      const double dx = grid_.CentreX(col) - px;
      const double d2 = dx * dx + dy * dy;
      const double cell_reach2 = reach2_[first + static_cast<size_t>(col)];
      if (!(d2 <= max2 && (merged ? d2 <= cell_reach2 : d2 < cell_reach2))) continue;
      if (span.col_begin < 0) span.col_begin = col;
      span.col_end = col + 1;
    }
    if (span.col_begin >= 0) marks->push_back(span);
  }
}

std::vector<LocalKriging::RowSpan> LocalKriging::JoinSpans(std::vector<RowSpan> marks) {
  std::sort(marks.begin(), marks.end(), [](const RowSpan& a, const RowSpan& b) {
    return a.row != b.row ? a.row < b.row : a.col_begin < b.col_begin;
  });
  std::vector<RowSpan> spans;
  for (const RowSpan& m : marks) {
    // Overlapping, or apart by less than a walk's restart costs: one walk along the row.
    if (!spans.empty() && spans.back().row == m.row &&
        m.col_begin <= spans.back().col_end + kJoinGapCells) {
      spans.back().col_end = std::max(spans.back().col_end, m.col_end);
    } else {
      spans.push_back(m);
    }
  }
  return spans;
}

StatusOr<LocalUpdate> LocalKriging::Add(const Reading& reading) { return AddAll({reading}); }

StatusOr<LocalUpdate> LocalKriging::AddAll(const std::vector<Reading>& readings) {
  BIONIC_RETURN_IF_ERROR(CheckFinite(readings));
  LocalUpdate update;
  // The cells' neighbourhoods before the readings judge each of them: a neighbourhood only
  // shrinks as locations join, so that marks every cell the readings change (and perhaps a few
  // more). Each reading marks a span per row around it; readings apart in one row stay apart,
  // so that a batch costs the cells around its readings, not whole rows between them.
  const double reach2 = ReachOfAnyCell2();
  std::vector<RowSpan> marks;
  for (const Reading& r : readings) {
    bool merged = false;
    const size_t location = StoreReading(r, &merged);
    update.merged = update.merged || merged;
    MarkChangedCells(locs_.x[location], locs_.y[location], merged, reach2, &marks);
  }
  search_->Grow(locs_.size());
  const std::vector<RowSpan> spans = JoinSpans(std::move(marks));
  for (const RowSpan& span : spans) {
    update.cells += static_cast<size_t>(span.col_end - span.col_begin);
  }
  if (update.cells > grid_.cells() / 2) {
    update.cells = grid_.cells();
    BIONIC_RETURN_IF_ERROR(KrigeAll());
  } else {
    BIONIC_RETURN_IF_ERROR(KrigeSpans(spans));
  }
  return update;
}

Status LocalKriging::AddAllWithModel(const std::vector<Reading>& readings,
                                     const VariogramModel& model) {
  std::string error;
  if (!model.IsValid(&error)) return Status::InvalidArgument(error);
  BIONIC_RETURN_IF_ERROR(CheckFinite(readings));
  for (const Reading& r : readings) {
    bool merged = false;
    StoreReading(r, &merged);
  }
  search_->Grow(locs_.size());
  return KrigeAllWith(model);
}

Status LocalKriging::SetModel(const VariogramModel& model) {
  std::string error;
  if (!model.IsValid(&error)) return Status::InvalidArgument(error);
  const bool rescale = model.type == model_.type && model.shape == model_.shape &&
                       model.range == model_.range &&
                       model.nugget * model_.sill() == model_.nugget * model.sill() &&
                       (options_.duplicates == DuplicatePolicy::kMerge ||
                        options_.measurement_error_variance == 0.0);
  if (rescale) {
    // C' = kC leaves every neighbourhood's weights and Lagrange mean as they are; the
    // variance scales by k.
    const double k = model.sill() / model_.sill();
    for (double& v : variance_) v *= k;
    model_ = model;
    return Status::Ok();
  }
  return KrigeAllWith(model);
}

Status LocalKriging::KrigeAllWith(const VariogramModel& model) {
  return RebuildWithOrRestore(&model_, model, [this] { return KrigeAll(); });
}

LocationCovariances LocalKriging::Covariances() const {
  LocationCovariances covariances;
  covariances.x = &locs_.x;
  covariances.y = &locs_.y;
  covariances.value = &locs_.value;
  covariances.model = model_;
  covariances.options = options_;
  return covariances;
}

StatusOr<std::vector<Prediction>> LocalKriging::Predict(
    const std::vector<TargetPoint>& targets) const {
  const LocationCovariances covariances = Covariances();
  const size_t nmax = std::min(neighbourhood_.nmax, locs_.size());
  NeighbourhoodSystem system(covariances, nmax);
  std::vector<Neighbour> neighbours;
  std::vector<Prediction> out;
  out.reserve(targets.size());
  for (const TargetPoint& t : targets) {
    if (!std::isfinite(t.x_m) || !std::isfinite(t.y_m)) {
      return Status::InvalidArgument("a prediction target has a non-finite position");
    }
    search_->Nearest(t.x_m, t.y_m, nmax, neighbourhood_.maxdist_m, &neighbours);
    if (neighbours.empty()) {
      const double nan = std::numeric_limits<double>::quiet_NaN();
      out.push_back({nan, nan});
      continue;
    }
    system.Clear();
    if (!system.MoveTo(neighbours)) {
      return Status::Internal("local kriging: a neighbourhood is not positive definite");
    }
    out.push_back(system.At(t.x_m, t.y_m));
  }
  return out;
}

size_t LocalKriging::cells_without_estimate() const {
  return static_cast<size_t>(
      std::count_if(estimate_.begin(), estimate_.end(), [](double v) { return std::isnan(v); }));
}

size_t LocalKriging::MemoryBytes() const {
  size_t bytes =
      (estimate_.capacity() + variance_.capacity() + reach2_.capacity()) * sizeof(double);
  bytes += locs_.CapacityBytes();
  bytes += search_->MemoryBytes();
  for (const auto& [key, list] : buckets_) {
    bytes += sizeof(key) + sizeof(list) + list.capacity() * sizeof(uint32_t);
  }
  return bytes;
}

}  // namespace bionic::geostat
