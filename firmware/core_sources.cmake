# The core's sources, relative to firmware/. One list for the two builds of the core: the host
# library (firmware/CMakeLists.txt) and the clang/libFuzzer build (tests/firmware/fuzz). The
# PlatformIO build compiles the same folder (platformio.ini).
set(BIONIC_FIRMWARE_CORE_SOURCES
    sensor_core/channel.cpp
    sensor_core/json_writer.cpp
    sensor_core/line_assembler.cpp
    sensor_core/notification_framer.cpp
    sensor_core/printable.cpp
    sensor_core/protocol.cpp
    sensor_core/result.cpp
    sensor_core/sdi12_command.cpp
    sensor_core/sdi12_crc.cpp
    sensor_core/sdi12_reader.cpp
    sensor_core/sdi12_response.cpp
    sensor_core/sensor_node.cpp
    sensor_core/sensor_profile.cpp
    sensor_core/sensor_profiles.cpp
    sensor_core/soil_ph.cpp
    sensor_core/teros12.cpp)
