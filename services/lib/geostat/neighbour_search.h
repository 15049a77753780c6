// The nearest data locations of a point, from a k-d tree (nanoflann) built over the locations,
// rebuilt as locations are added (the newest few are scanned directly until then). Ties are broken
// by location index and the result is ordered by (distance, index), so a neighbourhood does not
// depend on how the tree was built: from one batch, or one location at a time.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

namespace bionic::geostat {

struct Neighbour {
  uint32_t index;    // location index
  double distance2;  // squared distance to the query point, m²
};

class NeighbourSearch {
 public:
  // The locations are x[i], y[i]: the caller's arrays, which must outlive this object and may
  // only grow (Add tells how far).
  NeighbourSearch(const std::vector<double>& x, const std::vector<double>& y);
  ~NeighbourSearch();
  NeighbourSearch(const NeighbourSearch&) = delete;
  NeighbourSearch& operator=(const NeighbourSearch&) = delete;

  // Indexes the locations [size(), count).
  void Grow(size_t count);
  size_t size() const;

  // The most neighbours a query returns.
  static constexpr size_t kMaxQuery = 1024;

  // The at most `k` (≤ kMaxQuery) locations nearest (x, y) whose distance is at most
  // max_distance_m (which may be infinite), nearest first, ties by index. `out` is replaced.
  // Safe to call from several threads at once (Grow is not).
  void Nearest(double x, double y, size_t k, double max_distance_m,
               std::vector<Neighbour>* out) const;

  // The locations Nearest returns, in no particular order but the farthest (the k-th) last,
  // found by a search of the locations within `bound_m` of (x, y): for tens of neighbours a
  // radius search is cheaper than a nearest-k one. Any bound gives the same locations; one that
  // holds k locations but few more is fastest, as the previous cell's k-th distance plus the
  // step to this one does along a row. A bound holding fewer than k locations (within
  // max_distance_m) costs both searches.
  void NearestWithin(double x, double y, size_t k, double max_distance_m, double bound_m,
                     std::vector<Neighbour>* out) const;

  // Bytes of the index (the tree's nodes and index arrays).
  size_t MemoryBytes() const;

 private:
  struct Index;
  std::unique_ptr<Index> index_;
};

}  // namespace bionic::geostat
