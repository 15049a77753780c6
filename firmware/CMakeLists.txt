# Sensor firmware: the host-built core, its simulator and its tests (see firmware/README.md).
# The board layer (esp32/) is built by PlatformIO (platformio.ini), not here: no ESP32 compiler
# is packaged for Debian 12.

include(${CMAKE_CURRENT_SOURCE_DIR}/core_sources.cmake)
list(TRANSFORM BIONIC_FIRMWARE_CORE_SOURCES PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/
     OUTPUT_VARIABLE firmware_core_sources)

# Built the way the board builds it: C++17 (GCC 8.4 of Arduino-ESP32 2.x has no C++20), no
# exceptions, no RTTI. A construct the board could not compile fails here first.
add_library(bionic_firmware_core STATIC ${firmware_core_sources})
add_library(bionic::firmware_core ALIAS bionic_firmware_core)
target_include_directories(bionic_firmware_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
set_target_properties(bionic_firmware_core PROPERTIES CXX_STANDARD 17)
target_compile_options(bionic_firmware_core PRIVATE -fno-exceptions -fno-rtti)

# The simulated TEROS-12 and the stdin/stdout phone, shared by the simulator and the tests.
add_library(bionic_firmware_sim STATIC sim/simulated_sensor.cpp sim/stdio_link.cpp
                                       sim/sim_config.cpp sim/sim_runner.cpp)
add_library(bionic::firmware_sim ALIAS bionic_firmware_sim)
target_link_libraries(bionic_firmware_sim PUBLIC bionic::firmware_core CLI11::CLI11)

add_executable(bionic-sensor-sim sim/main.cpp)
target_link_libraries(bionic-sensor-sim PRIVATE bionic::firmware_sim)
set_target_properties(bionic-sensor-sim PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
