#include "gis/session_crs.h"

namespace bionic::gis {

OGRSpatialReference SessionCrs(const session::SessionSpec& spec) {
  OGRSpatialReference srs;
  srs.SetWellKnownGeogCS("WGS84");
  srs.SetAE(spec.origin_lat_deg, spec.origin_lon_deg, 0.0, 0.0);
  srs.SetProjCS(("Bionic Swarm session " + spec.session_id).c_str());
  srs.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
  return srs;
}

OGRSpatialReference Wgs84() {
  OGRSpatialReference srs;
  srs.SetWellKnownGeogCS("WGS84");
  srs.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
  return srs;
}

}  // namespace bionic::gis
