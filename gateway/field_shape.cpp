#include "gateway/field_shape.h"

#include <cpl_conv.h>
#include <cpl_vsi.h>
#include <gdal_priv.h>
#include <ogr_api.h>
#include <ogr_geometry.h>
#include <ogr_spatialref.h>
#include <ogrsf_frmts.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <memory>
#include <mutex>
#include <set>

#include "core/geo.h"
#include "core/options_check.h"

namespace bionic::gateway {
namespace {

void RegisterGdalOnce() {
  static std::once_flag once;
  std::call_once(once, [] { GDALAllRegister(); });
}

std::string Lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}

// The document in GDAL's in-memory file system for as long as this lives.
class MemFile {
 public:
  MemFile(const std::string& text, const std::string& extension) {
    static std::atomic<uint64_t> counter{0};
    path_ = "/vsimem/bionic-field-" + std::to_string(++counter) + extension;
    VSILFILE* f = VSIFileFromMemBuffer(path_.c_str(),
                                       reinterpret_cast<GByte*>(const_cast<char*>(text.data())),
                                       static_cast<vsi_l_offset>(text.size()), FALSE);
    if (f != nullptr) VSIFCloseL(f);
  }
  ~MemFile() { VSIUnlink(path_.c_str()); }
  MemFile(const MemFile&) = delete;
  MemFile& operator=(const MemFile&) = delete;
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

struct PreparedDeleter {
  void operator()(OGRPreparedGeometryH p) const { OGRDestroyPreparedGeometry(p); }
};
using Prepared = std::unique_ptr<std::remove_pointer_t<OGRPreparedGeometryH>, PreparedDeleter>;

Prepared Prepare(const OGRGeometry& g) {
  return Prepared(OGRCreatePreparedGeometry(OGRGeometry::ToHandle(const_cast<OGRGeometry*>(&g))));
}

// Calls f(longitude, latitude) for each vertex of the outer rings of a (multi)polygon.
template <typename F>
void ForEachOuterVertex(const OGRGeometry& g, F&& f) {
  const OGRwkbGeometryType type = wkbFlatten(g.getGeometryType());
  if (type == wkbMultiPolygon) {
    const OGRMultiPolygon* mp = g.toMultiPolygon();
    for (int i = 0; i < mp->getNumGeometries(); ++i) ForEachOuterVertex(*mp->getGeometryRef(i), f);
  } else if (type == wkbPolygon) {
    const OGRLinearRing* ring = g.toPolygon()->getExteriorRing();
    for (int i = 0; ring != nullptr && i < ring->getNumPoints(); ++i)
      f(ring->getX(i), ring->getY(i));
  }
}

std::string RoleOf(OGRFeature& feature) {
  for (const char* field : {"role", "Role", "ROLE", "Name", "name"}) {
    const int i = feature.GetFieldIndex(field);
    if (i >= 0 && feature.IsFieldSetAndNotNull(i)) {
      std::string role = Lower(feature.GetFieldAsString(i));
      role.erase(std::remove_if(role.begin(), role.end(),
                                [](unsigned char c) { return c == '-' || c == '_' || c == ' '; }),
                 role.end());
      if (role == "boundary" || role == "nogo") return role;
    }
  }
  return "";
}

// The field's polygons in WGS84: its one boundary and its no-go areas.
struct FieldPolygons {
  std::unique_ptr<OGRGeometry> boundary;
  std::vector<std::unique_ptr<OGRGeometry>> nogos;
};

// Reads the GeoJSON or KML document: polygons only, each valid and in WGS84, exactly one of
// them the boundary ("role": "boundary", or the only polygon) and the others no-go areas.
StatusOr<FieldPolygons> ReadFieldPolygons(const std::string& document) {
  const size_t start = document.find_first_not_of(" \t\r\n");
  if (start == std::string::npos) return Status::InvalidArgument("fieldGeojson is empty");
  RegisterGdalOnce();
  const bool kml = document[start] == '<';
  MemFile file(document, kml ? ".kml" : ".geojson");
  const char* geojson_drivers[] = {"GeoJSON", nullptr};
  const char* kml_drivers[] = {"LIBKML", "KML", nullptr};
  CPLErrorReset();
  GDALDatasetUniquePtr ds(GDALDataset::Open(file.path().c_str(), GDAL_OF_VECTOR | GDAL_OF_READONLY,
                                            kml ? kml_drivers : geojson_drivers, nullptr, nullptr));
  if (!ds) {
    return Status::InvalidArgument(std::string("fieldGeojson is not a readable ") +
                                   (kml ? "KML document" : "GeoJSON FeatureCollection") + ": " +
                                   CPLGetLastErrorMsg());
  }

  OGRSpatialReference wgs84;
  wgs84.SetWellKnownGeogCS("WGS84");
  wgs84.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);  // x = longitude
  std::vector<std::unique_ptr<OGRGeometry>> boundaries, nogos, unnamed;
  for (OGRLayer* layer : ds->GetLayers()) {
    std::unique_ptr<OGRCoordinateTransformation> to_wgs84;
    const OGRSpatialReference* srs = layer->GetSpatialRef();
    if (srs != nullptr && !srs->IsSame(&wgs84)) {
      to_wgs84.reset(OGRCreateCoordinateTransformation(srs, &wgs84));
      if (!to_wgs84) return Status::InvalidArgument("the field's CRS cannot be turned into WGS84");
    }
    for (auto& feature : *layer) {
      const OGRGeometry* g = feature->GetGeometryRef();
      if (g == nullptr) continue;
      const OGRwkbGeometryType type = wkbFlatten(g->getGeometryType());
      if (type != wkbPolygon && type != wkbMultiPolygon) continue;  // points, lines: notes
      std::unique_ptr<OGRGeometry> copy(g->clone());
      copy->flattenTo2D();
      if (to_wgs84 && copy->transform(to_wgs84.get()) != OGRERR_NONE) {
        return Status::InvalidArgument("a polygon of the field cannot be turned into WGS84");
      }
      if (!copy->IsValid()) {
        return Status::InvalidArgument(
            "a polygon of the field crosses itself; fix it in QGIS (Vector > Geometry Tools > "
            "Check Validity) and export again");
      }
      const std::string role = RoleOf(*feature);
      (role == "boundary" ? boundaries
       : role == "nogo"   ? nogos
                          : unnamed)
          .push_back(std::move(copy));
    }
  }
  if (boundaries.empty() && nogos.empty() && unnamed.size() == 1) boundaries.swap(unnamed);
  if (boundaries.size() != 1) {
    return Status::InvalidArgument(
        "the field needs exactly one polygon with \"role\": \"boundary\" (found " +
        std::to_string(boundaries.size()) + "); no-go areas have \"role\": \"nogo\"");
  }
  if (!unnamed.empty()) {
    return Status::InvalidArgument(std::to_string(unnamed.size()) +
                                   " polygon(s) have no \"role\" (\"boundary\" or \"nogo\")");
  }
  return FieldPolygons{std::move(boundaries.front()), std::move(nogos)};
}

// The grid's frame at the bounding box's south-west corner, moved so that every vertex of
// the boundary has east, north ≥ 0 in it (meridians converge: the corner in degrees is not
// quite the corner in metres); the boundary's extent east and north of it, metres.
LatLon FrameOrigin(const OGRGeometry& boundary, const OGREnvelope& env, double* max_e,
                   double* max_n) {
  LatLon origin{env.MinY, env.MinX};
  for (int pass = 0; pass < 2; ++pass) {
    const LocalFrame frame(origin.lat_deg, origin.lon_deg);
    double min_e = 0.0, min_n = 0.0;
    *max_e = *max_n = 0.0;
    ForEachOuterVertex(boundary, [&](double lon, double lat) {
      double e, n;
      frame.ToLocal(lat, lon, &e, &n);
      min_e = std::min(min_e, e);
      min_n = std::min(min_n, n);
      *max_e = std::max(*max_e, e);
      *max_n = std::max(*max_n, n);
    });
    if (min_e >= 0.0 && min_n >= 0.0) break;
    origin = frame.ToWgs84(min_e, min_n);
  }
  return origin;
}

// Cell (col, row) is an obstacle: its centre outside the boundary, or its area overlapped by
// a no-go area by more than options.nogo_overlap_share.
bool CellBlocked(const LocalFrame& frame, int col, int row, double cell_size_m,
                 const Prepared& inside, const FieldPolygons& field,
                 const std::vector<Prepared>& prepared_nogos, const FieldShapeOptions& options) {
  const std::vector<std::unique_ptr<OGRGeometry>>& nogos = field.nogos;
  const double e0 = col * cell_size_m, n0 = row * cell_size_m;
  const LatLon centre = frame.ToWgs84(e0 + 0.5 * cell_size_m, n0 + 0.5 * cell_size_m);
  OGRPoint point(centre.lon_deg, centre.lat_deg);
  bool blocked = !OGRPreparedGeometryContains(inside.get(), OGRGeometry::ToHandle(&point));
  if (!blocked && !nogos.empty()) {
    OGRLinearRing ring;
    for (const auto& [de, dn] : {std::pair{0.0, 0.0}, {1.0, 0.0}, {1.0, 1.0}, {0.0, 1.0}}) {
      const LatLon p = frame.ToWgs84(e0 + de * cell_size_m, n0 + dn * cell_size_m);
      ring.addPoint(p.lon_deg, p.lat_deg);
    }
    ring.closeRings();
    OGRPolygon cell;
    cell.addRing(&ring);
    const double area = cell.get_Area();
    for (size_t k = 0; k < nogos.size() && !blocked; ++k) {
      if (!OGRPreparedGeometryIntersects(prepared_nogos[k].get(), OGRGeometry::ToHandle(&cell)))
        continue;
      std::unique_ptr<OGRGeometry> overlap(cell.Intersection(nogos[k].get()));
      const OGRwkbGeometryType t = overlap ? wkbFlatten(overlap->getGeometryType()) : wkbUnknown;
      double overlap_area = 0.0;
      if (t == wkbPolygon) overlap_area = overlap->toPolygon()->get_Area();
      if (t == wkbMultiPolygon) overlap_area = overlap->toMultiPolygon()->get_Area();
      if (t == wkbGeometryCollection) overlap_area = overlap->toGeometryCollection()->get_Area();
      blocked = overlap_area > options.nogo_overlap_share * area;
    }
  }
  return blocked;
}

}  // namespace

StatusOr<FieldGrid> GridFromFieldShape(const std::string& document, double cell_size_m,
                                       const FieldShapeOptions& options) {
  if (std::string error; !options.IsValid(&error)) return Status::InvalidArgument(error);
  if (!(cell_size_m >= 0.5 && cell_size_m <= 1000.0)) {
    return Status::InvalidArgument("the cell size must be between 0.5 and 1000 metres");
  }
  StatusOr<FieldPolygons> field = ReadFieldPolygons(document);
  if (!field.ok()) return field.status();
  const OGRGeometry& boundary = *field->boundary;
  OGREnvelope env;
  boundary.getEnvelope(&env);
  if (!ValidLatLon(env.MinY, env.MinX) || !ValidLatLon(env.MaxY, env.MaxX)) {
    return Status::InvalidArgument("the boundary's coordinates are not WGS84 longitude, latitude");
  }
  double max_e = 0.0, max_n = 0.0;
  const LatLon origin = FrameOrigin(boundary, env, &max_e, &max_n);
  FieldGrid grid;
  grid.cell_size_m = cell_size_m;
  // A cell is in the field when its centre is: a column or row whose centres lie beyond the
  // boundary's extent (121 m with 10 m cells: a 13th column centred at 125 m) would be all
  // obstacle, so the grid ends at the last centre inside the extent. The half cell also absorbs
  // the millimetres by which GIS tools and this frame differ on a boundary of a round size.
  grid.width = std::max(2, static_cast<int>(std::ceil(max_e / cell_size_m - 0.5)));
  grid.height = std::max(2, static_cast<int>(std::ceil(max_n / cell_size_m - 0.5)));
  if (grid.width > options.max_cells_per_side || grid.height > options.max_cells_per_side) {
    char buffer[200];
    std::snprintf(buffer, sizeof buffer,
                  "the boundary is %.0f m × %.0f m: with cells of %g m that is more than %d "
                  "cells on a side; choose larger cells",
                  max_e, max_n, cell_size_m, options.max_cells_per_side);
    return Status::InvalidArgument(buffer);
  }
  grid.origin_lat_deg = origin.lat_deg;
  grid.origin_lon_deg = origin.lon_deg;
  grid.nogo_areas = static_cast<int>(field->nogos.size());

  const LocalFrame frame(origin.lat_deg, origin.lon_deg);
  Prepared inside = Prepare(boundary);
  std::vector<Prepared> prepared_nogos;
  for (const auto& g : field->nogos) prepared_nogos.push_back(Prepare(*g));
  for (int row = 0; row < grid.height; ++row) {
    for (int col = 0; col < grid.width; ++col) {
      if (CellBlocked(frame, col, row, cell_size_m, inside, *field, prepared_nogos, options)) {
        api::Cell c;
        c.set_col(col);
        c.set_row(row);
        grid.obstacles.push_back(c);
      }
    }
  }
  if (grid.obstacles.size() >= static_cast<size_t>(grid.width) * grid.height) {
    return Status::InvalidArgument(
        "no cell of the field is free: the cells are larger than the "
        "boundary, or the no-go areas cover it");
  }
  return grid;
}

Status ApplyFieldShape(api::CreateSessionRequest* request) {
  if (request->field_geojson().empty()) return Status::Ok();
  const double cell =
      request->cell_size_m() > 0.0 ? request->cell_size_m() : request->grid().cell_size_m();
  auto shape = GridFromFieldShape(request->field_geojson(), cell);
  if (!shape.ok()) return shape.status();
  request->set_centre_on_first_agent(false);
  api::Grid* g = request->mutable_grid();
  g->set_origin_lat_deg(shape->origin_lat_deg);
  g->set_origin_lon_deg(shape->origin_lon_deg);
  g->set_cell_size_m(shape->cell_size_m);
  g->set_width_cells(static_cast<uint32_t>(shape->width));
  g->set_height_cells(static_cast<uint32_t>(shape->height));
  std::set<std::pair<int, int>> cells;
  for (const api::Cell& c : request->obstacles()) {
    if (c.col() < 0 || c.row() < 0 || c.col() >= shape->width || c.row() >= shape->height) {
      return Status::InvalidArgument("obstacle cell (" + std::to_string(c.col()) + ", " +
                                     std::to_string(c.row()) + ") is outside the field's grid");
    }
    cells.insert({c.col(), c.row()});
  }
  for (const api::Cell& c : shape->obstacles) {
    if (cells.insert({c.col(), c.row()}).second) *request->add_obstacles() = c;
  }
  return Status::Ok();
}

bool FieldShapeOptions::IsValid(std::string* error) const {
  return OptionsCheck("FieldShapeOptions", error)
      .That(nogo_overlap_share >= 0 && nogo_overlap_share < 1, "nogo_overlap_share",
            "must be in [0, 1)")
      .Range("max_cells_per_side", max_cells_per_side, 1, 4096)
      .ok();
}

}  // namespace bionic::gateway
