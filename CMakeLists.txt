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
# Off in the package preset: the .deb and the image need the binary, not the test programs
# (about half of a full build).
option(BIONIC_BUILD_TESTS "Build the tests and register them with CTest" ON)
# -march. The default, x86-64-v2 (SSE4.2, POPCNT: every x86-64 CPU since about 2009), makes a
# binary, package or image that runs on other machines. The release preset that ./bionic and CI
# use sets `native`: kriging is dominated by dense linear algebra, and the build machine's own
# vector units (AVX-512 on the reference laptop) roughly halve its time (docs/development.md).
set(BIONIC_ARCH "x86-64-v2" CACHE STRING "Value for -march (empty: compiler default)")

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
if(BIONIC_BUILD_TESTS)
  find_package(GTest REQUIRED)
endif()

enable_testing()

add_subdirectory(idl)
add_subdirectory(services)
add_subdirectory(gateway)
add_subdirectory(firmware)
if(BIONIC_BUILD_TESTS)
  add_subdirectory(tests)
endif()

# The installed layout (cmake --install, the .deb): the binary, the web app, the docs, an example
# parameters file, a systemd unit and a man page made at build time from `bionic --help`.
include(GNUInstallDirs)
set(CMAKE_INSTALL_DOCDIR ${CMAKE_INSTALL_DATAROOTDIR}/doc/bionic-swarm)
install(TARGETS bionic RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# The pages only: the web app's development files stay out (the gateway refuses them anyway).
install(DIRECTORY webapp/ DESTINATION ${CMAKE_INSTALL_DATADIR}/bionic-swarm/webapp
        PATTERN node_modules EXCLUDE PATTERN test EXCLUDE PATTERN "package*.json" EXCLUDE
        PATTERN README.md EXCLUDE PATTERN eslint.config.js EXCLUDE PATTERN jsconfig.json EXCLUDE
        PATTERN ".prettier*" EXCLUDE)
install(DIRECTORY deploy/dds/ DESTINATION ${CMAKE_INSTALL_DATADIR}/bionic-swarm/dds)
install(DIRECTORY docs/ DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(FILES README.md LICENSE NOTICE CITATION.cff DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(FILES deploy/bionic.toml DESTINATION ${CMAKE_INSTALL_FULL_SYSCONFDIR}/bionic-swarm)
install(FILES deploy/systemd/bionic-swarm.service DESTINATION lib/systemd/system)
find_program(HELP2MAN help2man REQUIRED)
add_custom_command(
  OUTPUT ${CMAKE_BINARY_DIR}/bionic.1
  COMMAND ${HELP2MAN} --no-info --version-string=${PROJECT_VERSION}
          "--name=people with phones and soil sensors mapping a field as a swarm"
          --output=${CMAKE_BINARY_DIR}/bionic.1 $<TARGET_FILE:bionic>
  DEPENDS bionic
  COMMENT "Making the man page bionic.1 with help2man")
add_custom_target(man_page ALL DEPENDS ${CMAKE_BINARY_DIR}/bionic.1)
install(FILES ${CMAKE_BINARY_DIR}/bionic.1 DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)

# `cpack -G DEB` in the build folder: bionic-swarm_<version>_amd64.deb. Its Depends are the
# packages of the libraries the binary loads, found by dpkg-shlibdeps, as for the image.
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME bionic-swarm)
set(CPACK_PACKAGE_VENDOR "The Bionic Swarm developers")
# No list or address receives mail for the package yet: the reserved .invalid domain says so.
set(CPACK_PACKAGE_CONTACT "The Bionic Swarm developers <maintainers@bionic-swarm.invalid>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY
    "human-in-the-loop swarm soil mapping: kriging, Score-Biased Search, a phone gateway")
set(CPACK_PACKAGE_DESCRIPTION
    "Services on DDS that let a team of people with phones and Bluetooth soil sensors act as a robot swarm, and the simulation study of the paper they implement.")
set(CPACK_PACKAGE_INSTALL_DIRECTORY /usr)
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
# The parameters file is the operator's: an upgrade keeps their edits (dpkg asks).
set(CPACK_DEBIAN_PACKAGE_CONTROL_EXTRA ${PROJECT_SOURCE_DIR}/deploy/debian/conffiles)
# gdal-bin and sqlite3 read the exports and back up the store; fastdds-tools has the Discovery
# Server for deployments past one machine.
set(CPACK_DEBIAN_PACKAGE_SUGGESTS "gdal-bin, sqlite3, fastdds-tools")
include(CPack)
