#include "geostat/neighbour_search.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <nanoflann.hpp>

namespace bionic::geostat {
namespace {

// The point cloud as nanoflann reads it: the caller's coordinate arrays, up to `count`.
struct Cloud {
  const std::vector<double>* x;
  const std::vector<double>* y;
  size_t count = 0;

  size_t kdtree_get_point_count() const { return count; }
  double kdtree_get_pt(size_t i, size_t dim) const { return dim == 0 ? (*x)[i] : (*y)[i]; }
  template <class Box>
  bool kdtree_get_bbox(Box&) const {
    return false;
  }
};

using Tree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, Cloud>, Cloud,
                                                 2, uint32_t>;

// Points per leaf: nanoflann's default (10) is tuned for single queries; kriging asks for tens
// of neighbours, where larger leaves scan faster than deeper trees.
constexpr size_t kLeafSize = 16;
// Locations added since the tree was built are scanned one by one; past this many (or an
// sixteenth of the tree, whichever is more) the tree is built again over all of them. A rebuild
// costs O(n log n) once per that many additions; the scan costs at most that many distances.
constexpr size_t kMinRecent = 64;

// A lambda rather than a function, so that the sorts inline it (a function pointer is called
// for every comparison).
constexpr auto Closer = [](const Neighbour& a, const Neighbour& b) {
  return a.distance2 < b.distance2 || (a.distance2 == b.distance2 && a.index < b.index);
};

// A nanoflann result set of every location strictly nearer than a radius, straight into the
// caller's neighbours and unordered: no per-point insertion into a sorted list, which is what a
// k-nearest search of tens of neighbours spends its time on.
class WithinRadius {
 public:
  WithinRadius(double radius2, std::vector<Neighbour>* out) : radius2_(radius2), out_(out) {}
  size_t size() const { return out_->size(); }
  bool full() const { return true; }
  bool addPoint(double distance2, uint32_t index) {
    if (distance2 < radius2_) out_->push_back({index, distance2});
    return true;
  }
  double worstDist() const { return radius2_; }

 private:
  double radius2_;
  std::vector<Neighbour>* out_;
};

}  // namespace

struct NeighbourSearch::Index {
  Cloud cloud;  // the locations in the tree: [0, cloud.count)
  std::unique_ptr<Tree> tree;
  size_t size = 0;  // every location: the tree's, then the recent ones
  const std::vector<double>& x;
  const std::vector<double>& y;
  Index(const std::vector<double>& xs, const std::vector<double>& ys)
      : cloud{&xs, &ys, 0}, x(xs), y(ys) {}

  void Rebuild() {
    cloud.count = size;
    tree = std::make_unique<Tree>(2, cloud, nanoflann::KDTreeSingleIndexAdaptorParams(kLeafSize));
    tree->buildIndex();
  }
};

NeighbourSearch::NeighbourSearch(const std::vector<double>& x, const std::vector<double>& y)
    : index_(std::make_unique<Index>(x, y)) {}

NeighbourSearch::~NeighbourSearch() = default;

void NeighbourSearch::Grow(size_t count) {
  if (count <= index_->size) return;
  index_->size = count;
  const size_t recent = count - index_->cloud.count;
  if (recent > std::max(kMinRecent, index_->cloud.count / 16) || index_->tree == nullptr) {
    index_->Rebuild();
  }
}

size_t NeighbourSearch::size() const { return index_->size; }

void NeighbourSearch::Nearest(double x, double y, size_t k, double max_distance_m,
                              std::vector<Neighbour>* out) const {
  out->clear();
  const Index& index = *index_;
  if (k == 0 || index.size == 0) return;
  const double query[2] = {x, y};
  const double max2 = max_distance_m * max_distance_m;
  const auto distance2 = [&](uint32_t i) {
    const double dx = index.x[i] - x, dy = index.y[i] - y;
    return dx * dx + dy * dy;
  };
  // From the tree one more than asked: a tie across the k-th place shows as equal k-th and
  // (k+1)-th. The recent locations all take part.
  const size_t in_tree = index.cloud.count;
  const size_t want = std::min(k + 1, in_tree);
  uint32_t indices[NeighbourSearch::kMaxQuery + 1];
  double d2[NeighbourSearch::kMaxQuery + 1];
  size_t found = 0;
  if (want > 0) {
    nanoflann::KNNResultSet<double, uint32_t, size_t> knn(want);
    knn.init(indices, d2);
    index.tree->findNeighbors(knn, query, nanoflann::SearchParams());
    found = knn.size();
  }
  for (size_t i = 0; i < found; ++i) {
    if (d2[i] <= max2) out->push_back({indices[i], d2[i]});
  }
  std::sort(out->begin(), out->end(), Closer);
  // The recent locations join the k + 1 nearest in order; the others cannot matter.
  for (size_t i = in_tree; i < index.size; ++i) {
    const Neighbour candidate{static_cast<uint32_t>(i), distance2(static_cast<uint32_t>(i))};
    if (candidate.distance2 > max2) continue;
    if (out->size() > k && !Closer(candidate, out->back())) continue;
    out->insert(std::upper_bound(out->begin(), out->end(), candidate, Closer), candidate);
    if (out->size() > k + 1) out->pop_back();
  }
  if (out->size() > k && (*out)[k].distance2 == (*out)[k - 1].distance2 && found == want &&
      want == k + 1) {
    // Every location of the tree as near as the k-th, so that the index decides among them.
    const double radius2 =
        std::nextafter((*out)[k - 1].distance2, std::numeric_limits<double>::infinity());
    std::vector<std::pair<uint32_t, double>> within;
    nanoflann::RadiusResultSet<double, uint32_t> radius(radius2, within);
    index.tree->findNeighbors(radius, query, nanoflann::SearchParams());
    out->clear();
    for (const auto& [i, d] : within) out->push_back({i, d});
    for (size_t i = in_tree; i < index.size; ++i) {
      const double d = distance2(static_cast<uint32_t>(i));
      if (d <= max2) out->push_back({static_cast<uint32_t>(i), d});
    }
    std::sort(out->begin(), out->end(), Closer);
  }
  if (out->size() > k) out->resize(k);
}

void NeighbourSearch::NearestWithin(double x, double y, size_t k, double max_distance_m,
                                    double bound_m, std::vector<Neighbour>* out) const {
  const double max2 = max_distance_m * max_distance_m;
  const double bound2 = bound_m * bound_m;
  // Every location within maxdist when the bound reaches beyond it; else every one within the
  // bound (radius searches take those strictly nearer than their radius).
  const double radius2 =
      std::nextafter(std::min(bound2, max2), std::numeric_limits<double>::infinity());
  const Index& index = *index_;
  if (k == 0 || index.size == 0 || !std::isfinite(radius2)) {
    Nearest(x, y, k, max_distance_m, out);
    return;
  }
  out->clear();
  if (index.cloud.count > 0) {
    const double query[2] = {x, y};
    WithinRadius within(radius2, out);
    index.tree->findNeighbors(within, query, nanoflann::SearchParams(32, 0.0f, false));
  }
  for (size_t i = index.cloud.count; i < index.size; ++i) {
    const double dx = index.x[i] - x, dy = index.y[i] - y;
    const double d2 = dx * dx + dy * dy;
    if (d2 < radius2) out->push_back({static_cast<uint32_t>(i), d2});
  }
  // A bound inside maxdist that holds fewer than k was too tight to tell; one beyond it found
  // every location within maxdist, however few.
  if (out->size() < k && bound2 < max2) {
    Nearest(x, y, k, max_distance_m, out);
    return;
  }
  // Every location left out is farther than every one kept: the k nearest are among these, and
  // so are all that tie with the k-th. Selecting them leaves the k-th last; ordering the rest
  // would cost a walk along a row a tenth of its time, and a neighbourhood is a set.
  if (out->size() > k) {
    std::nth_element(out->begin(), out->begin() + static_cast<std::ptrdiff_t>(k - 1), out->end(),
                     Closer);
    out->resize(k);
  } else if (!out->empty()) {
    std::iter_swap(std::max_element(out->begin(), out->end(), Closer), out->end() - 1);
  }
}

size_t NeighbourSearch::MemoryBytes() const {
  if (index_->tree == nullptr) return 0;
  return index_->tree->usedMemory(*index_->tree);
}

}  // namespace bionic::geostat
