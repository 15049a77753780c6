// A regular grid of square cells in a local metric frame (x east, y north, metres). Shared by
// kriging, planning, synthetic fields and metrics, which all index cells the same way:
// index = row * width + col, row 0 at the south edge, column 0 at the west edge. A layer over
// the grid (an estimate, a variance, an obstacle mask) is a vector of cells() values in that
// order.
//
//   GridSpec grid{0.0, 0.0, 10.0, 15, 15};  // 150 m × 150 m in 10 m cells, origin at (0, 0)
//   std::string error;
//   if (!grid.IsValid(&error)) return Status::InvalidArgument(error);
//   std::vector<double> layer(grid.cells(), 0.0);
//   int col, row;
//   if (grid.CellOf(east_m, north_m, &col, &row)) layer[grid.Index(col, row)] = value;
//
// A live session's grid has its origin at (0, 0), the session's WGS84 origin (core/geo.h); the
// simulation study uses 1 m cells, so there a cell and a metre are the same.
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

// The geometry of a grid. Plain data: check it with IsValid where it enters the program (a
// session's config, a study's); the accessors below assume a valid spec and check no bounds.
struct GridSpec {
  double origin_x_m = 0.0;   // west edge of column 0, metres in the local frame
  double origin_y_m = 0.0;   // south edge of row 0, metres in the local frame
  double cell_size_m = 1.0;  // edge of a square cell, metres
  int width = 0;             // cells along x
  int height = 0;            // cells along y

  // Number of cells, width × height: the length of a layer.
  size_t cells() const { return static_cast<size_t>(width) * static_cast<size_t>(height); }
  // Position of (col, row) in a layer. Requires Contains(col, row); nothing is checked.
  size_t Index(int col, int row) const {
    return static_cast<size_t>(row) * static_cast<size_t>(width) + static_cast<size_t>(col);
  }
  // The inverse of Index, for index < cells().
  int ColOf(size_t index) const { return static_cast<int>(index % static_cast<size_t>(width)); }
  int RowOf(size_t index) const { return static_cast<int>(index / static_cast<size_t>(width)); }
  // Centre of a cell, metres in the local frame: origin + (i + 0.5) · cell_size.
  double CentreX(int col) const { return origin_x_m + (col + 0.5) * cell_size_m; }
  double CentreY(int row) const { return origin_y_m + (row + 0.5) * cell_size_m; }
  // True when (col, row) is a cell of the grid.
  bool Contains(int col, int row) const {
    return col >= 0 && row >= 0 && col < width && row < height;
  }
  // The cell containing a point given in metres; false when the point lies outside the grid,
  // and *col and *row are then left as they were. A cell holds its west and south edges, so a
  // point on the grid's east or north border is outside.
  bool CellOf(double x_m, double y_m, int* col, int* row) const {
    const double fx = std::floor((x_m - origin_x_m) / cell_size_m);
    const double fy = std::floor((y_m - origin_y_m) / cell_size_m);
    if (!(fx >= 0 && fy >= 0 && fx < width && fy < height)) return false;
    *col = static_cast<int>(fx);
    *row = static_cast<int>(fy);
    return true;
  }
  // Extent of the grid, metres.
  double WidthM() const { return width * cell_size_m; }
  double HeightM() const { return height * cell_size_m; }
  double DiagonalM() const { return std::hypot(WidthM(), HeightM()); }
  // True when the spec can be used: a positive, finite cell size, at least one cell each way, a
  // finite origin. Otherwise false, with *error naming the field and the rule; `error` must not
  // be null.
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
