// A regular grid of square cells in a local metric frame (x east, y north, metres). Shared by
// kriging, planning, synthetic fields and metrics, which all index cells the same way:
// index = row * width + col, row 0 at the south edge, column 0 at the west edge.
#pragma once

#include <cmath>
#include <cstddef>
#include <string>

namespace bionic {

// A grid cell: column (west → east) and row (south → north), 0-based.
struct Cell {
  int col = 0;
  int row = 0;
  bool operator==(const Cell& o) const { return col == o.col && row == o.row; }
  bool operator!=(const Cell& o) const { return !(*this == o); }
};

struct GridSpec {
  double origin_x_m = 0.0;   // west edge of column 0, metres in the local frame
  double origin_y_m = 0.0;   // south edge of row 0, metres in the local frame
  double cell_size_m = 1.0;  // edge of a square cell, metres
  int width = 0;             // cells along x
  int height = 0;            // cells along y

  size_t cells() const { return static_cast<size_t>(width) * static_cast<size_t>(height); }
  size_t Index(int col, int row) const {
    return static_cast<size_t>(row) * static_cast<size_t>(width) + static_cast<size_t>(col);
  }
  int ColOf(size_t index) const { return static_cast<int>(index % static_cast<size_t>(width)); }
  int RowOf(size_t index) const { return static_cast<int>(index / static_cast<size_t>(width)); }
  // Centre of a cell: origin + (i + 0.5) · cell_size.
  double CentreX(int col) const { return origin_x_m + (col + 0.5) * cell_size_m; }
  double CentreY(int row) const { return origin_y_m + (row + 0.5) * cell_size_m; }
  bool Contains(int col, int row) const {
    return col >= 0 && row >= 0 && col < width && row < height;
  }
  // The cell containing a point; false when the point lies outside the grid.
  bool CellOf(double x_m, double y_m, int* col, int* row) const {
    const double fx = std::floor((x_m - origin_x_m) / cell_size_m);
    const double fy = std::floor((y_m - origin_y_m) / cell_size_m);
    if (!(fx >= 0 && fy >= 0 && fx < width && fy < height)) return false;
    *col = static_cast<int>(fx);
    *row = static_cast<int>(fy);
    return true;
  }
  double WidthM() const { return width * cell_size_m; }
  double HeightM() const { return height * cell_size_m; }
  double DiagonalM() const { return std::hypot(WidthM(), HeightM()); }
  // Checks the spec; the message names the field and the rule.
  bool IsValid(std::string* error) const {
    if (!(cell_size_m > 0) || !std::isfinite(cell_size_m)) {
      *error = "GridSpec.cell_size_m must be a positive number of metres";
      return false;
    }
    if (width <= 0 || height <= 0) {
      *error = "GridSpec.width and height must be at least 1 cell";
      return false;
    }
    if (!std::isfinite(origin_x_m) || !std::isfinite(origin_y_m)) {
      *error = "GridSpec.origin must be finite";
      return false;
    }
    return true;
  }
};

}  // namespace bionic
