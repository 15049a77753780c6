cmake_minimum_required(VERSION 3.25)
project(bionic_swarm VERSION 0.1.0 LANGUAGES C CXX)

# Every dependency comes from a Debian 12 package installed by deploy/setup-debian.sh; the
# versions noted here are the ones that package set provides and the code is written against.
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
list(APPEND CMAKE_MODULE_PATH /usr/share/cmake/geographiclib)

option(BIONIC_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
# Kriging is dominated by dense linear algebra; letting the compiler use the build machine's
# vector units (AVX-512 on the reference laptop) roughly halves its time. Container images
# that must run on other CPUs set this to a portable level such as x86-64-v2.
set(BIONIC_ARCH "native" CACHE STRING "Value for -march (empty: compiler default)")

if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

add_compile_options(-Wall -Wextra)
if(BIONIC_ARCH)
  add_compile_options(-march=${BIONIC_ARCH})
endif()
if(BIONIC_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Threads REQUIRED)
find_package(fastcdr REQUIRED)
find_package(fastrtps 2.9 REQUIRED)
find_package(Protobuf 3.21 REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Ceres 2.1 REQUIRED)
find_package(CLI11 2.1 REQUIRED)
find_package(nlohmann_json 3.11 REQUIRED)
find_package(SQLite3 REQUIRED)
find_package(GeographicLib REQUIRED)
find_package(PNG REQUIRED)
# GDAL/OGR (with GEOS inside): field shapes, and the GIS exports (GeoTIFF, COG, ASCII grid,
# GeoPackage).
find_package(GDAL CONFIG REQUIRED)
find_package(Boost 1.74 REQUIRED)
# Header-only, from Debian's libnanoflann-dev (its CMake config is not packaged).
find_path(NANOFLANN_INCLUDE_DIR nanoflann.hpp REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
pkg_check_modules(QRENCODE REQUIRED IMPORTED_TARGET libqrencode)
find_package(OpenSSL REQUIRED)
find_package(GTest REQUIRED)

enable_testing()

add_subdirectory(idl)
add_subdirectory(services)
add_subdirectory(gateway)
add_subdirectory(firmware)
add_subdirectory(tests)
