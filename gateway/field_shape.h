// A field's shape from a GIS file: the boundary polygon and its no-go areas, as drawn in QGIS or
// Google Earth, become the session's grid and its obstacle cells (the planner and kriging take
// obstacles through the SessionConfig's mask, so nothing else needs to know about polygons).
// Geometry is read and tested with GDAL/OGR (GEOS underneath), never by hand.
#pragma once

#include <string>
#include <vector>

#include <api/v1/bionic_api.pb.h>

#include "core/status.h"

namespace bionic::gateway {

namespace api = ::bionic::api::v1;

struct FieldShapeOptions {
  // A cell touching a no-go area is an obstacle when the overlap is more than this share of
  // the cell: a polygon drawn along cell edges does not block its neighbours.
  double nogo_overlap_share = 0.01;
  int max_cells_per_side = 1000;  // as for any grid

  // Whether the options can be used; otherwise false, with "FieldShapeOptions.<field> …" in *error.
  bool IsValid(std::string* error) const;
};

struct FieldGrid {
  double origin_lat_deg = 0.0, origin_lon_deg = 0.0;  // south-west corner of cell (0, 0)
  double cell_size_m = 0.0;
  int width = 0, height = 0;
  std::vector<api::Cell> obstacles;  // outside the boundary or in a no-go area
  int nogo_areas = 0;
};

// Reads a GeoJSON FeatureCollection (or a KML document) holding one polygon whose "role" (or,
// in KML, whose name) is "boundary", and any number of polygons with role "nogo". Without any
// role, a single polygon is the boundary. Coordinates are WGS84 (a GeoJSON "crs" member naming
// another CRS is transformed). The grid is the boundary's bounding box, aligned with east and
// north, in cells of `cell_size_m`; a cell whose centre lies outside the boundary is an obstacle.
StatusOr<FieldGrid> GridFromFieldShape(const std::string& document, double cell_size_m,
                                       const FieldShapeOptions& options = {});

// For POST /api/v1/sessions: a request with field_geojson gets the fixed grid and the obstacle
// cells of its shape (cell size from cell_size_m or grid.cell_size_m). Others are unchanged.
Status ApplyFieldShape(api::CreateSessionRequest* request);

}  // namespace bionic::gateway
