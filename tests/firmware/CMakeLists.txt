# Host tests of the sensor firmware (firmware/). Every ctest name starts with "firmware." so
# `ctest -R firmware` selects them.
include(GoogleTest)

function(firmware_test name)
  add_executable(${name} ${ARGN})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE bionic::firmware_sim nlohmann_json::nlohmann_json
                                        GTest::gtest_main)
  # Without RTTI, as the core is built: a test's subclass of a core interface (a sensor
  # profile) needs the interface's typeinfo otherwise, which the core does not emit.
  target_compile_options(${name} PRIVATE -fno-rtti)
  gtest_discover_tests(${name} TEST_PREFIX "firmware." DISCOVERY_TIMEOUT 60
                       PROPERTIES TIMEOUT 120)
endfunction()

firmware_test(firmware_sdi12_test sdi12_crc_test.cpp sdi12_response_test.cpp
              sdi12_reader_test.cpp)
firmware_test(firmware_teros12_test teros12_test.cpp sensor_profile_test.cpp)
firmware_test(firmware_protocol_test json_writer_test.cpp line_assembler_test.cpp
              notification_framer_test.cpp protocol_test.cpp)
firmware_test(firmware_node_test sensor_node_test.cpp simulated_sensor_test.cpp)
firmware_test(firmware_sim_cli_test sim_cli_test.cpp)
target_compile_definitions(
  firmware_sim_cli_test
  PRIVATE BIONIC_SENSOR_SIM="$<TARGET_FILE:bionic-sensor-sim>"
          BIONIC_SENSOR_PROTOCOL_DOC="${PROJECT_SOURCE_DIR}/docs/sensor-protocol.md")
add_dependencies(firmware_sim_cli_test bionic-sensor-sim)

# libFuzzer targets for the SDI-12 reply parser/reader and the phone line protocol, built by
# clang in a project of their own (fuzz/CMakeLists.txt) and run briefly as tests: a fixed
# number of inputs from a fixed seed, starting from the committed corpus in fuzz/corpus.
find_program(BIONIC_FUZZ_CXX NAMES clang++-14 clang++)
set(fuzz_toolchain_works FALSE)
if(BIONIC_FUZZ_CXX)
  # clang without libclang-rt-14-dev compiles but cannot link -fsanitize=fuzzer.
  set(probe_dir ${CMAKE_CURRENT_BINARY_DIR}/fuzz-probe)
  file(WRITE ${probe_dir}/probe.cpp
       "#include <cstddef>\n#include <cstdint>\n"
       "extern \"C\" int LLVMFuzzerTestOneInput(const uint8_t*, size_t) { return 0; }\n")
  execute_process(
    COMMAND ${BIONIC_FUZZ_CXX} -fsanitize=fuzzer,address,undefined probe.cpp -o probe
    WORKING_DIRECTORY ${probe_dir}
    RESULT_VARIABLE probe_result
    OUTPUT_QUIET ERROR_QUIET)
  if(probe_result EQUAL 0)
    set(fuzz_toolchain_works TRUE)
  endif()
endif()

if(fuzz_toolchain_works)
  include(ExternalProject)
  set(fuzz_build_dir ${CMAKE_CURRENT_BINARY_DIR}/fuzz-build)
  ExternalProject_Add(
    firmware_fuzzers
    SOURCE_DIR ${CMAKE_CURRENT_SOURCE_DIR}/fuzz
    BINARY_DIR ${fuzz_build_dir}
    CMAKE_ARGS -DCMAKE_CXX_COMPILER=${BIONIC_FUZZ_CXX}
               -DBIONIC_FIRMWARE_DIR=${PROJECT_SOURCE_DIR}/firmware
    # The sub-build tracks its own dependencies; running it every time costs a no-op ninja.
    BUILD_ALWAYS TRUE
    INSTALL_COMMAND ""
    BUILD_BYPRODUCTS ${fuzz_build_dir}/sdi12_response_fuzz ${fuzz_build_dir}/line_protocol_fuzz)

  # Runs chosen so each fuzzer takes a few seconds on the 2-core reference machine.
  foreach(spec "sdi12_response;sdi12_response_fuzz;100000;256"
               "line_protocol;line_protocol_fuzz;20000;256")
    list(GET spec 0 name)
    list(GET spec 1 binary)
    list(GET spec 2 runs)
    list(GET spec 3 max_len)
    add_test(NAME firmware.fuzz.${name}
             COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/run_fuzzer.sh ${fuzz_build_dir}/${binary}
                     ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/corpus/${name}
                     ${CMAKE_CURRENT_BINARY_DIR}/fuzz-scratch/${name} ${runs} ${max_len})
    set_tests_properties(firmware.fuzz.${name} PROPERTIES TIMEOUT 120)
  endforeach()
else()
  # Fails loudly rather than skipping: a CI without the fuzzer would otherwise look green.
  add_test(NAME firmware.fuzz.toolchain
           COMMAND sh -c "echo 'clang++ with libFuzzer not found: install the Debian packages clang and libclang-rt-14-dev' >&2; exit 1")
endif()
