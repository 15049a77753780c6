// Session requests for the gateway's tests: a fixed grid at the tests' origin (40.7643 N,
// 74.1712 W), as the dashboard sends it.
#pragma once

#include <cstdint>
#include <string>

#include <api/v1/bionic_api.pb.h>

namespace bionic::testing {

inline api::v1::CreateSessionRequest GridRequest(uint32_t width_cells, uint32_t height_cells,
                                                 double cell_size_m = 10.0,
                                                 const std::string& name = "") {
  api::v1::CreateSessionRequest request;
  if (!name.empty()) request.set_name(name);
  api::v1::Grid* grid = request.mutable_grid();
  grid->set_origin_lat_deg(40.7643);
  grid->set_origin_lon_deg(-74.1712);
  grid->set_cell_size_m(cell_size_m);
  grid->set_width_cells(width_cells);
  grid->set_height_cells(height_cells);
  return request;
}

}  // namespace bionic::testing
