# The libraries, each included as "<folder>/…". Algorithms first (free of middleware), then
# the DDS layer, the session model and the store, then the study and the field analysis.
configure_file(core/build_info.h.in ${CMAKE_CURRENT_BINARY_DIR}/generated/core/build_info.h)

# Status, logging, CSV, files, grids and geodesy: what every other part uses.
add_library(bionic_core STATIC core/status.cpp core/log.cpp core/env.cpp core/csv.cpp
  core/atomic_file.cpp core/subprocess.cpp core/shutdown.cpp core/png_image.cpp core/data_dir.cpp
  core/thread_priority.cpp core/options_check.cpp)
add_library(bionic::core ALIAS bionic_core)
target_include_directories(bionic_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}
                                              ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(bionic_core PUBLIC Threads::Threads ${GeographicLib_LIBRARIES} PRIVATE PNG::PNG)
target_include_directories(bionic_core SYSTEM PUBLIC ${GeographicLib_INCLUDE_DIRS})

# Geostatistics: variogram models, the empirical variogram, the Ceres fit, Ordinary Kriging.
add_library(bionic_geostat STATIC
  geostat/variogram_model.cpp geostat/empirical_variogram.cpp geostat/variogram_fit.cpp
  geostat/ordinary_kriging.cpp geostat/ordinary_kriging_engine.cpp
  geostat/ordinary_kriging_covariances.cpp
  geostat/ordinary_kriging_kernel_sums.cpp
  geostat/ordinary_kriging_factor.cpp geostat/neighbour_search.cpp geostat/neighbourhood_system.cpp
  geostat/local_kriging.cpp geostat/live_kriging.cpp geostat/kriging_footprint.cpp
  geostat/proxy_maps.cpp)
add_library(bionic::geostat ALIAS bionic_geostat)
target_link_libraries(bionic_geostat PUBLIC bionic::core Eigen3::Eigen PRIVATE Ceres::ceres)
target_include_directories(bionic_geostat SYSTEM PRIVATE ${Boost_INCLUDE_DIRS} ${NANOFLANN_INCLUDE_DIR})
# GCC 12 reports a false -Wmaybe-uninitialized inside its own avx512fintrin.h wherever Eigen's
# AVX-512 kernels are inlined (GCC bug 105593); nothing in this project's code is involved, so
# the warning is off for code that links the Eigen-based libraries.
target_compile_options(bionic_geostat PUBLIC -Wno-maybe-uninitialized)

# Synthetic fields (fBm, obstacles).
pkg_check_modules(FFTW3 REQUIRED IMPORTED_TARGET fftw3)
add_library(bionic_fields STATIC fields/fbm.cpp fields/obstacles.cpp)
add_library(bionic::fields ALIAS bionic_fields)
target_link_libraries(bionic_fields PUBLIC bionic::core PRIVATE PkgConfig::FFTW3)

# The search library: the strategy interface, its registry and shared planning rules, SBS's
# score, A*, the spiral, the partition; then the strategies, one line each (docs/extending.md).
add_library(bionic_search STATIC search/astar.cpp search/score.cpp search/spiral.cpp
  search/goal_weight.cpp search/start_rule.cpp
  search/partition.cpp search/planner.cpp search/planning_tools.cpp
  search/strategy_registry.cpp
  search/strategies/sbs.cpp
  search/strategies/ptp.cpp
  search/strategies/spiral.cpp
  search/strategies/wander.cpp
  search/strategies/max_variance.cpp
  search/strategies/coverage.cpp search/strategies/coverage_design.cpp
  search/strategies/external.cpp
)
add_library(bionic::search ALIAS bionic_search)
target_link_libraries(bionic_search PUBLIC bionic::fields nlohmann_json::nlohmann_json)

# Map metrics (CA, SSE) and the hypothesis tests.
add_library(bionic_metrics STATIC metrics/map_metrics.cpp metrics/hypothesis.cpp)
add_library(bionic::metrics ALIAS bionic_metrics)
target_link_libraries(bionic_metrics PUBLIC bionic::core)
target_include_directories(bionic_metrics SYSTEM PRIVATE ${Boost_INCLUDE_DIRS})

# What every service node keeps of the samples it receives, free of Fast DDS: their metadata,
# who each instance and writer speaks for, when a burst has passed.
add_library(bionic_node INTERFACE)
add_library(bionic::node ALIAS bionic_node)
target_include_directories(bionic_node INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})

# The DDS layer: participant, topics and their QoS, the service loop, heartbeats.
add_library(bionic_dds STATIC dds/dds_options.cpp dds/topics.cpp dds/qos.cpp dds/participant.cpp
  dds/listeners.cpp
  dds/json_codec.cpp dds/service_status.cpp dds/strategy_field.cpp)
add_library(bionic::dds ALIAS bionic_dds)
target_link_libraries(bionic_dds PUBLIC bionic::core bionic::node bionic::dds_types fastrtps fastcdr
  nlohmann_json::nlohmann_json)

# The session model: a SessionConfig as the grid, frame, obstacles and settings the libraries take.
add_library(bionic_session STATIC session/session_spec.cpp session/kriging_capacity.cpp
            session/map_patch.cpp)
target_link_libraries(bionic_session PUBLIC bionic::search bionic::geostat bionic::dds)

# GIS files through GDAL, in one CRS per session: the map as GeoTIFF, COG and ESRI ASCII grids,
# the readings as a GeoPackage.
add_library(bionic_gis STATIC gis/session_crs.cpp gis/gdal_support.cpp gis/map_raster.cpp
  gis/readings_layer.cpp)
target_link_libraries(bionic_gis PUBLIC bionic_session GDAL::GDAL)

# The SQLite store of sessions, readings, maps and goals, and its exports.
add_library(bionic_store STATIC store/sqlite.cpp store/session_store.cpp store/export.cpp)
target_link_libraries(bionic_store PUBLIC bionic::dds bionic_session bionic_gis SQLite::SQLite3)

# The simulation study (bionic study).
add_library(bionic_study STATIC study/simulation.cpp study/study_config.cpp study/run_store.cpp
  study/study_runner.cpp study/study_report.cpp study/svg_plot.cpp study/ablation.cpp
  study/run_plan.cpp study/dry_run.cpp study/comparisons.cpp study/goal_weight_sweep.cpp
  study/report_tables.cpp)
add_library(bionic::study ALIAS bionic_study)
target_link_libraries(bionic_study PUBLIC bionic::search bionic::metrics bionic::geostat
  nlohmann_json::nlohmann_json)

# The field experiment's analysis (bionic analyze).
add_library(bionic_analysis STATIC analysis/field_analysis.cpp)
target_link_libraries(bionic_analysis PUBLIC bionic_store bionic_session bionic::study
  bionic::metrics bionic::geostat)
