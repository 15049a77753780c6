include(GoogleTest)

add_library(bionic_test_support INTERFACE)
target_include_directories(bionic_test_support INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(bionic_test_support INTERFACE bionic::dds GTest::gtest)

# One line per test executable. DDS tests pick their own domain ids (see each file), so ctest
# can run them in parallel.
function(bionic_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE bionic_test_support GTest::gtest)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
endfunction()

# A test of people through an in-process gateway with the real services behind it as processes
# of the `bionic` executable (tests/support/services_under_test.h).
function(bionic_system_test name)
  bionic_unit_test(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE bionic_gateway bionic_services)
  target_compile_definitions(${name} PRIVATE BIONIC_EXE="$<TARGET_FILE:bionic>")
  add_dependencies(${name} bionic)
endfunction()

bionic_test(dds_slice_test dds/dds_slice_test.cpp)

add_test(NAME cli.usage COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/cli_usage_test.sh $<TARGET_FILE:bionic>)
# The README's first command, end to end (DDS domain 130)
add_test(NAME cli.demo COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/demo_cli_test.sh $<TARGET_FILE:bionic>)
set_tests_properties(cli.demo PROPERTIES TIMEOUT 120)
# The field analysis on three recorded demo sessions with different starts (DDS domain 132)
add_test(NAME cli.analyze_demo_sessions
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/analyze_demo_test.sh $<TARGET_FILE:bionic>)
set_tests_properties(cli.analyze_demo_sessions PROPERTIES TIMEOUT 240)
# `bionic export` as GeoTIFF, COG, ASCII grid and GeoPackage, read by gdalinfo and ogrinfo
add_test(NAME cli.export_gis COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/export_gis_test.sh $<TARGET_FILE:bionic>)
set_tests_properties(cli.export_gis PROPERTIES TIMEOUT 120)
# `bionic --config FILE`: flag over file over default, up's services read their sections
add_test(NAME cli.config_file COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/config_file_test.sh
         $<TARGET_FILE:bionic> ${PROJECT_SOURCE_DIR})
set_tests_properties(cli.config_file PROPERTIES TIMEOUT 120)
add_test(NAME format.clang_format COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/format_check.sh ${PROJECT_SOURCE_DIR})
# Libraries include only libraries; services, libraries and their own folder; the rooms are
# read from the tree (architecture.md).
add_test(NAME layout.dependency_rule
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/dependency_rule.sh ${PROJECT_SOURCE_DIR})
# No source file over 600 lines unless its top says why (architecture.md).
add_test(NAME layout.file_length COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/file_length.sh ${PROJECT_SOURCE_DIR})
# No production function over 120 lines, but the ones listed in function_length_known.txt,
# which may only shrink.
add_test(NAME layout.function_length
         COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/function_length.py ${PROJECT_SOURCE_DIR})
# Every options struct has an IsValid whose messages name "<Struct>.<field>".
add_test(NAME layout.options_convention
         COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/options_convention.py ${PROJECT_SOURCE_DIR})
# Clang's thread-safety analysis (-Wthread-safety -Werror) over every translation unit that
# locks a Mutex or declares what one guards (core/thread_annotations.h); GCC ignores the
# annotations. It parses with the build's own flags, so it runs after the build.
add_test(NAME layout.thread_safety
         COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/thread_safety_check.py ${PROJECT_SOURCE_DIR}
                 ${PROJECT_BINARY_DIR})
set_tests_properties(layout.thread_safety PROPERTIES TIMEOUT 900)
# A strategy is named only in its own file: the rest takes names from the registry.
add_test(NAME layout.strategy_names
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/search/strategy_names_test.sh ${PROJECT_SOURCE_DIR})

# Geostatistics
# bionic_unit_test(name sources... [LINK libraries...])
function(bionic_unit_test name)
  cmake_parse_arguments(PARSE_ARGV 1 ARG "" "" "LINK")
  add_executable(${name} ${ARG_UNPARSED_ARGUMENTS})
  target_link_libraries(${name} PRIVATE bionic_test_support GTest::gtest_main ${ARG_LINK})
  target_compile_definitions(${name} PRIVATE BIONIC_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
endfunction()

# The DDS layer: the node loop shared by the services (DDS domain 149), paced writers of
# fragmented maps under injected fragment loss (DDS domains 166, 167, 170), a writer per
# instance (172), the CDR codec
bionic_unit_test(dds_test dds/service_pump_test.cpp dds/paced_writer_test.cpp
  dds/instance_writers_test.cpp dds/cdr_codec_test.cpp
  LINK bionic::dds)
# The nodes' bookkeeping, free of DDS
bionic_unit_test(node_bookkeeping_test node/node_bookkeeping_test.cpp LINK bionic::node)
# Geostatistics: the engines, their agreement with gstat, the variogram, live kriging
bionic_unit_test(geostat_test geostat/ordinary_kriging_test.cpp geostat/gstat_agreement_test.cpp
  geostat/local_kriging_test.cpp geostat/variogram_test.cpp geostat/live_kriging_test.cpp
  geostat/kriging_footprint_test.cpp
  LINK bionic::geostat)
add_test(NAME cli.krige COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/krige_cli_test.sh $<TARGET_FILE:bionic>
         ${CMAKE_CURRENT_SOURCE_DIR}/data)

# Fields, search, metrics and the study
bionic_unit_test(fields_test fields/fields_test.cpp LINK bionic::fields)
bionic_unit_test(search_test search/astar_test.cpp search/planner_test.cpp
  search/strategy_registry_test.cpp search/max_variance_strategy_test.cpp
  search/coverage_strategy_test.cpp search/partition_test.cpp search/start_rule_test.cpp
  LINK bionic::search)
bionic_unit_test(metrics_test metrics/metrics_test.cpp LINK bionic::metrics)
# The study: runs, reports, neighbourhoods, team readings; sharding, merging shards and the
# dry-run estimate
bionic_unit_test(study_test study/study_test.cpp study/study_neighbourhood_test.cpp
  study/team_readings_test.cpp study/shard_test.cpp
  LINK bionic::study)
add_test(NAME study.independent_check
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/study/independent_check_test.sh $<TARGET_FILE:bionic>)
add_test(NAME cli.study_shards COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/study/shard_cli_test.sh $<TARGET_FILE:bionic>)
set_tests_properties(cli.study_shards PROPERTIES TIMEOUT 300)
add_test(NAME cli.study_team_flags
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/study_team_flags_test.sh $<TARGET_FILE:bionic>)
# The same study as a Slurm array job on a single-node Slurm started by the test (as root; its
# own munge key, ports and state; skipped with the reason when Slurm cannot start)
add_test(NAME study.slurm_array COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/study/slurm_study_test.sh
         $<TARGET_FILE:bionic> ${PROJECT_SOURCE_DIR})
set_tests_properties(study.slurm_array PROPERTIES TIMEOUT 420 SKIP_RETURN_CODE 77)
# The compose files parse and name what the image has (deploy/smoke.sh runs them for real)
add_test(NAME deploy.compose_files COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/deploy/compose_files_test.py
         $<TARGET_FILE:bionic> ${PROJECT_SOURCE_DIR})
# LICENSE, NOTICE (every library the binary needs) and CITATION.cff
add_test(NAME deploy.license_files COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/deploy/license_files_test.py
         $<TARGET_FILE:bionic> ${PROJECT_SOURCE_DIR})
# The .deb from cpack: Depends, contents, conffile; unpacked, it runs and serves its web app
add_test(NAME deploy.package COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/deploy/package_test.sh ${CMAKE_BINARY_DIR})
set_tests_properties(deploy.package PROPERTIES TIMEOUT 300)
# ./bionic's build progress lines
add_test(NAME deploy.build_progress COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/deploy/build_progress_test.sh
         ${PROJECT_SOURCE_DIR})
add_subdirectory(firmware)

# The services' logic (no DDS), the store and the exports
bionic_unit_test(service_logic_test services/kriging_sessions_test.cpp
  services/planner_sessions_test.cpp services/sim_swarm_test.cpp services/store_test.cpp
  services/ownership_test.cpp services/supervisor_test.cpp services/recorder_test.cpp
  services/node_logic_test.cpp services/session_worker_test.cpp services/planner_lanes_test.cpp
  services/map_patch_test.cpp LINK bionic_services)

# The GIS exports through GDAL, read back (no files, no DDS)
bionic_unit_test(gis_export_test gis/gis_export_test.cpp LINK bionic_gis)

# Replay and the field analysis, reading a store (replay on DDS domain 129)
bionic_unit_test(store_tools_test services/store_tools_test.cpp LINK bionic_services)

# The live system as separate processes (each test on its own DDS domain, 111–119)
bionic_unit_test(live_system_test services/live_system_test.cpp LINK bionic_services)
target_compile_definitions(live_system_test PRIVATE BIONIC_EXE="$<TARGET_FILE:bionic>")
add_dependencies(live_system_test bionic)

# People through the gateway, with kriging, planner and recorder processes: three answered
# and kept apart; four sent to their start spots on a ring (DDS domains 131, 133)
bionic_system_test(agents_apart_test services/agents_apart_test.cpp)

# A season of sessions: seventy ended, a restart, an old one exported and deleted (DDS domain
# 151), with kriging, planner and recorder processes.
bionic_system_test(season_test services/season_test.cpp)

# The map catches up after the recorder and then kriging are killed mid-burst (DDS domain 157).
bionic_system_test(map_catch_up_test services/map_catch_up_test.cpp)

# The largest grid at 3 readings a second for a minute, no service exiting (DDS domain 158).
bionic_system_test(limit_grid_test services/limit_grid_test.cpp)

# A session planned by the Cyclone DDS example outside the project, beside the project's own
# services, through the gateway's HTTP API (DDS domain 160).
bionic_system_test(external_planner_test services/external_planner_test.cpp)
target_compile_definitions(external_planner_test
  PRIVATE BIONIC_EXTERNAL_PLANNER="$<TARGET_FILE:bionic-external-planner>")
add_dependencies(external_planner_test bionic-external-planner)

# Three hosts as network namespaces, a Discovery Server, a host lost and back (needs root;
# skips otherwise). Its own process and network namespaces, so no domain id is shared.
add_executable(multi_host_test services/multi_host_test.cpp)
target_link_libraries(multi_host_test PRIVATE bionic_test_support bionic_services GTest::gtest_main)
target_compile_definitions(multi_host_test PRIVATE BIONIC_EXE="$<TARGET_FILE:bionic>"
  BIONIC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(multi_host_test bionic)
gtest_discover_tests(multi_host_test DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 150)

# The options convention: OptionsCheck and what the IsValid of people-facing options say
bionic_unit_test(options_convention_test core/options_convention_test.cpp
  LINK bionic_bench bionic_launcher bionic_analysis
  bionic_recorder bionic_study bionic_gateway)
# Atomic file writes from several writers of one file at once
bionic_unit_test(atomic_file_test core/atomic_file_test.cpp LINK bionic::core)

# The gateway's HTTP API (in-process, DDS domains 121–126) and its registry on its own
bionic_unit_test(gateway_api_test gateway/gateway_api_test.cpp LINK bionic_gateway)
bionic_unit_test(gateway_logic_test gateway/registry_test.cpp gateway/registry_archive_test.cpp
  gateway/gateway_store_test.cpp
  gateway/field_shape_test.cpp gateway/event_hub_test.cpp gateway/session_rules_test.cpp
  gateway/api_views_test.cpp gateway/reading_admission_test.cpp gateway/rate_limiter_test.cpp
  gateway/tokens_test.cpp gateway/kriging_admission_test.cpp gateway/refusals_test.cpp
  gateway/certificate_test.cpp LINK bionic_gateway)
# docs/openapi.yaml against a running gateway: every route described, every description served
add_test(NAME gateway.openapi COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/gateway/openapi_test.py
         $<TARGET_FILE:bionic> ${PROJECT_SOURCE_DIR})
set_tests_properties(gateway.openapi PROPERTIES TIMEOUT 240)
# The gateway against a hostile client: bounds, starvation, origins, disk faults (in-process,
# DDS domains 135–159, attackers on other 127.0.0.0/8 addresses), and its connection streams
bionic_unit_test(gateway_hostile_test gateway/hostile_bounds_test.cpp gateway/hostile_input_test.cpp
  gateway/hostile_round_two_test.cpp
  gateway/hostile_faults_test.cpp gateway/connection_stream_test.cpp
  LINK bionic_gateway bionic_recorder)

# The web app: its logic in Node, and the phones end to end in headless Chromium (DDS 180–181)
add_subdirectory(e2e)

# The gateway under concurrent phones, HTTPS, with the services behind it: a small, bounded run
# of `bionic bench gateway`, which fails if any reading is lost or doubled (DDS domain 127).
# Its timings are printed, never asserted.
add_test(NAME gateway.concurrent_phones_lose_nothing
         COMMAND bionic bench gateway --phones 12 --readings 5 --dashboards 2 --domain 127)
set_tests_properties(gateway.concurrent_phones_lose_nothing PROPERTIES TIMEOUT 300)
