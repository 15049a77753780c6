// The reading locations both kriging engines krige from. With merging, readings at one location
// (within the merge distance) become one location whose value is the mean of its readings, as
// gstat's zerodist handling with averaging does; otherwise every reading is a location.
#pragma once

#include <cstddef>
#include <vector>

#include "geostat/ordinary_kriging.h"

namespace bionic::geostat {

struct KrigingLocations {
  std::vector<double> x, y;   // metres in the grid's frame
  std::vector<double> value;  // the mean of the location's readings
  std::vector<double> sum;    // the sum of its readings' values
  std::vector<int> count;     // its readings

  size_t size() const { return x.size(); }
  // Appends a location of one reading; returns its index.
  size_t Append(const Reading& r) {
    x.push_back(r.x_m);
    y.push_back(r.y_m);
    value.push_back(r.value);
    sum.push_back(r.value);
    count.push_back(1);
    return x.size() - 1;
  }
  // Adds a reading of `v` to location `i`.
  void Merge(size_t i, double v) {
    sum[i] += v;
    count[i] += 1;
    value[i] = sum[i] / count[i];
  }
  void PopBack() {
    x.pop_back();
    y.pop_back();
    value.pop_back();
    sum.pop_back();
    count.pop_back();
  }
  // What the vectors hold, bytes.
  size_t CapacityBytes() const {
    return (x.capacity() + y.capacity() + value.capacity() + sum.capacity()) * sizeof(double) +
           count.capacity() * sizeof(int);
  }
};

}  // namespace bionic::geostat
