# The firmware's libFuzzer targets. A project of its own, configured with clang by an
# ExternalProject in tests/firmware/CMakeLists.txt: libFuzzer needs clang's -fsanitize=fuzzer
# and the main build uses g++. It compiles the core from the same source list as the host
# library (firmware/core_sources.cmake), with the board's -fno-exceptions -fno-rtti and with
# asserts enabled, so a broken invariant stops the fuzzer.
cmake_minimum_required(VERSION 3.25)
project(bionic_firmware_fuzz LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT BIONIC_FIRMWARE_DIR)
  message(FATAL_ERROR "configure with -DBIONIC_FIRMWARE_DIR=<repository>/firmware")
endif()

include(${BIONIC_FIRMWARE_DIR}/core_sources.cmake)
list(TRANSFORM BIONIC_FIRMWARE_CORE_SOURCES PREPEND ${BIONIC_FIRMWARE_DIR}/
     OUTPUT_VARIABLE core_sources)

set(sanitizers -fsanitize=address,undefined -fno-sanitize-recover=undefined)
add_compile_options(-g -O1 -fno-omit-frame-pointer -Wall -Wextra ${sanitizers})
add_link_options(${sanitizers})

add_library(fuzz_firmware STATIC ${core_sources} ${BIONIC_FIRMWARE_DIR}/sim/simulated_sensor.cpp)
target_include_directories(fuzz_firmware PUBLIC ${BIONIC_FIRMWARE_DIR})
target_compile_options(fuzz_firmware PRIVATE -fsanitize=fuzzer-no-link -fno-exceptions -fno-rtti)

foreach(harness sdi12_response_fuzz line_protocol_fuzz)
  add_executable(${harness} ${harness}.cpp)
  target_link_libraries(${harness} PRIVATE fuzz_firmware)
  # The host tests' fakes (fake_phone_link.h).
  target_include_directories(${harness} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
  # Without RTTI like the core: UBSan's vptr check would otherwise want the typeinfo of the
  # core's polymorphic classes (the sensor profiles), which -fno-rtti does not emit.
  target_compile_options(${harness} PRIVATE -fsanitize=fuzzer -fno-rtti)
  target_link_options(${harness} PRIVATE -fsanitize=fuzzer)
endforeach()
