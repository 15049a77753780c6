# The tools, each included as "<folder>/…": they may use libraries, services and the gateway.

# The launcher (bionic up, bionic demo) starts the services as processes.
add_library(bionic_launcher STATIC launcher/supervisor.cpp launcher/demo.cpp launcher/up.cpp
  launcher/service_probe.cpp)
target_include_directories(bionic_launcher PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(bionic_launcher PUBLIC bionic_session bionic::dds bionic::fields
  bionic::metrics)

# Every service, for the CLI and the tests that use several of them.
add_library(bionic_services INTERFACE)
target_link_libraries(bionic_services INTERFACE bionic_kriging bionic_planner bionic_recorder
  bionic_simagent bionic_analysis bionic_launcher)

# Benchmarks behind `bionic bench`.
add_library(bionic_bench STATIC bench/kriging_bench.cpp bench/latency_bench.cpp bench/bench_options.cpp
  bench/gateway_bench.cpp bench/planner_bench.cpp bench/season_bench.cpp bench/flood_bench.cpp)
target_include_directories(bionic_bench PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(bionic_bench PUBLIC bionic::geostat bionic_services bionic_gateway PkgConfig::HTTPLIB
  OpenSSL::SSL OpenSSL::Crypto nlohmann_json::nlohmann_json)

# The bionic executable: one subcommand per file in cli/.
add_executable(bionic cli/main.cpp cli/parse.cpp cli/dds_flags.cpp cli/topics_command.cpp
  cli/version_command.cpp cli/krige_command.cpp cli/bench_command.cpp cli/study_command.cpp
  cli/services_command.cpp cli/launch_command.cpp cli/store_commands.cpp cli/gateway_command.cpp
  cli/status_command.cpp)
target_include_directories(bionic PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(bionic PRIVATE bionic::dds bionic::api_proto bionic::geostat bionic::study
  bionic_services bionic_gateway bionic_bench
  CLI11::CLI11
  nlohmann_json::nlohmann_json)
set_target_properties(bionic PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

# The example of a planner outside the project (docs/extending.md), on Cyclone DDS.
add_subdirectory(external_planner)
