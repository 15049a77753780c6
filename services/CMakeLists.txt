# Three kinds of room (docs/architecture.md):
#   lib/     the libraries: algorithms free of middleware, the DDS layer, the session model,
#            the store, the study; a library links only libraries;
#   <name>/  one folder per service process (kriging, planner, recorder, simagent), its logic
#            and the node that wires it to DDS; the gateway, the fifth, is at the top level;
#   tools/   the bionic CLI, the launcher (bionic up, bionic demo) and the benchmarks.
# Services are subcommands of the CLI, so one binary carries the system.
add_subdirectory(lib)

# A service's library: its folder is included as "<name>/…" beside the libraries.
function(bionic_service name)
  add_library(bionic_${name} STATIC ${ARGN})
  target_include_directories(bionic_${name} PUBLIC ${PROJECT_SOURCE_DIR}/services)
endfunction()
add_subdirectory(kriging)
add_subdirectory(planner)
add_subdirectory(recorder)
add_subdirectory(simagent)

add_subdirectory(tools)
