# Libraries first (algorithms free of middleware, then the DDS layer), then the CLI that
# links them all. Services are subcommands of the CLI so one binary carries the system.
configure_file(core/build_info.h.in ${CMAKE_CURRENT_BINARY_DIR}/generated/core/build_info.h)

add_library(bionic_core STATIC core/status.cpp core/log.cpp core/env.cpp core/csv.cpp
  core/atomic_file.cpp core/subprocess.cpp core/shutdown.cpp core/png_image.cpp core/data_dir.cpp)
add_library(bionic::core ALIAS bionic_core)
target_include_directories(bionic_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}
                                              ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(bionic_core PUBLIC Threads::Threads ${GeographicLib_LIBRARIES} PRIVATE PNG::PNG)
target_include_directories(bionic_core SYSTEM PUBLIC ${GeographicLib_INCLUDE_DIRS})

add_library(bionic_dds STATIC dds/dds_options.cpp dds/topics.cpp dds/qos.cpp dds/participant.cpp
  dds/json_codec.cpp dds/service_status.cpp)
add_library(bionic::dds ALIAS bionic_dds)
target_link_libraries(bionic_dds PUBLIC bionic::core bionic::dds_types fastrtps fastcdr
  nlohmann_json::nlohmann_json)


# Geostatistics: variogram models, the empirical variogram, the Ceres fit, Ordinary Kriging.
add_library(bionic_geostat STATIC
  geostat/variogram_model.cpp geostat/empirical_variogram.cpp geostat/variogram_fit.cpp
  geostat/ordinary_kriging.cpp geostat/live_kriging.cpp)
add_library(bionic::geostat ALIAS bionic_geostat)
target_link_libraries(bionic_geostat PUBLIC bionic::core Eigen3::Eigen PRIVATE Ceres::ceres)
target_include_directories(bionic_geostat SYSTEM PRIVATE ${Boost_INCLUDE_DIRS})
# GCC 12 reports a false -Wmaybe-uninitialized inside its own avx512fintrin.h wherever Eigen's
# AVX-512 kernels are inlined (GCC bug 105593); nothing in this project's code is involved, so
# the warning is off for code that links the Eigen-based libraries.
target_compile_options(bionic_geostat PUBLIC -Wno-maybe-uninitialized)

# The services: session model, store, and one library per service (logic + DDS node).
add_library(bionic_session STATIC session/session_spec.cpp)
target_link_libraries(bionic_session PUBLIC bionic::planning bionic::geostat bionic::dds_types)

add_library(bionic_store STATIC store/sqlite.cpp store/session_store.cpp store/export.cpp)
target_link_libraries(bionic_store PUBLIC bionic::dds bionic_session SQLite::SQLite3)

# The field experiment's analysis (bionic analyze), a library.
add_library(bionic_analysis STATIC analysis/field_analysis.cpp)
target_link_libraries(bionic_analysis PUBLIC bionic_store bionic_session bionic::study
  bionic::metrics bionic::geostat)

# One library per service: its logic and the node that wires it to DDS.
add_library(bionic_kriging STATIC kriging/kriging_sessions.cpp kriging/ownership.cpp
  kriging/kriging_service.cpp kriging/kriging_node.cpp)
target_link_libraries(bionic_kriging PUBLIC bionic_session bionic::dds bionic::geostat
  bionic::planning)
add_library(bionic_planner STATIC planner/planner_sessions.cpp planner/planner_node.cpp)
target_link_libraries(bionic_planner PUBLIC bionic_session bionic::dds bionic::planning)
add_library(bionic_recorder STATIC recorder/recorder.cpp recorder/recorder_node.cpp
  recorder/replay.cpp)
target_link_libraries(bionic_recorder PUBLIC bionic_store bionic::dds)
add_library(bionic_simagent STATIC simagent/sim_swarm.cpp simagent/simagent_node.cpp)
target_link_libraries(bionic_simagent PUBLIC bionic_session bionic::dds bionic::fields bionic::study)

# Tools: the launcher (bionic up, bionic demo) starts the services as processes.
add_library(bionic_launcher STATIC launcher/supervisor.cpp launcher/demo.cpp launcher/up.cpp
  launcher/service_probe.cpp)
target_link_libraries(bionic_launcher PUBLIC bionic_session bionic::dds bionic::fields
  bionic::metrics)

# Everything above, for the CLI and the tests that use several of them.
add_library(bionic_services INTERFACE)
target_link_libraries(bionic_services INTERFACE bionic_kriging bionic_planner bionic_recorder
  bionic_simagent bionic_analysis bionic_launcher)

# Benchmarks behind `bionic bench`.
add_library(bionic_bench STATIC bench/kriging_bench.cpp bench/latency_bench.cpp
  bench/gateway_bench.cpp bench/planner_bench.cpp)
target_link_libraries(bionic_bench PUBLIC bionic::geostat bionic_services PkgConfig::HTTPLIB
  OpenSSL::SSL OpenSSL::Crypto nlohmann_json::nlohmann_json)

# The bionic executable: one subcommand per file in cli/.
add_executable(bionic cli/main.cpp cli/parse.cpp cli/dds_flags.cpp cli/topics_command.cpp
  cli/version_command.cpp cli/krige_command.cpp cli/bench_command.cpp cli/study_command.cpp
  cli/services_command.cpp cli/launch_command.cpp cli/store_commands.cpp cli/gateway_command.cpp
  cli/status_command.cpp)
target_link_libraries(bionic PRIVATE bionic::dds bionic::api_proto bionic::geostat bionic::study
  bionic_services bionic_gateway bionic_bench
  CLI11::CLI11
  nlohmann_json::nlohmann_json)
set_target_properties(bionic PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

# Synthetic fields, planning, metrics and the simulation study.
pkg_check_modules(FFTW3 REQUIRED IMPORTED_TARGET fftw3)
add_library(bionic_fields STATIC fields/fbm.cpp fields/obstacles.cpp)
add_library(bionic::fields ALIAS bionic_fields)
target_link_libraries(bionic_fields PUBLIC bionic::core PRIVATE PkgConfig::FFTW3)

add_library(bionic_planning STATIC planning/astar.cpp planning/score.cpp planning/spiral.cpp
  planning/partition.cpp planning/planner.cpp)
add_library(bionic::planning ALIAS bionic_planning)
target_link_libraries(bionic_planning PUBLIC bionic::fields nlohmann_json::nlohmann_json)

add_library(bionic_metrics STATIC metrics/map_metrics.cpp metrics/hypothesis.cpp)
add_library(bionic::metrics ALIAS bionic_metrics)
target_link_libraries(bionic_metrics PUBLIC bionic::core)
target_include_directories(bionic_metrics SYSTEM PRIVATE ${Boost_INCLUDE_DIRS})

add_library(bionic_study STATIC study/simulation.cpp study/study_config.cpp study/run_store.cpp
  study/study_runner.cpp study/study_report.cpp study/svg_plot.cpp study/ablation.cpp
  study/run_plan.cpp study/dry_run.cpp)
add_library(bionic::study ALIAS bionic_study)
target_link_libraries(bionic_study PUBLIC bionic::planning bionic::metrics bionic::geostat
  nlohmann_json::nlohmann_json)
