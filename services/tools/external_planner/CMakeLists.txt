# The external planner of docs/extending.md: a separate program in C against Cyclone DDS, its
# types made from the project's IDL by Cyclone's idlc at build time. It links nothing of the
# project, as a planner written elsewhere would not.
find_package(CycloneDDS 0.10 REQUIRED)
idlc_generate(TARGET bionic_cyclone_types
  FILES ${PROJECT_SOURCE_DIR}/idl/dds/Common.idl ${PROJECT_SOURCE_DIR}/idl/dds/SessionConfig.idl
        ${PROJECT_SOURCE_DIR}/idl/dds/AgentState.idl ${PROJECT_SOURCE_DIR}/idl/dds/Measurement.idl
        ${PROJECT_SOURCE_DIR}/idl/dds/GoalAssignment.idl
  INCLUDES ${PROJECT_SOURCE_DIR}/idl/dds
  DEFAULT_EXTENSIBILITY final)
add_executable(bionic-external-planner external_planner.c)
target_link_libraries(bionic-external-planner PRIVATE bionic_cyclone_types CycloneDDS::ddsc)
target_compile_definitions(bionic-external-planner PRIVATE _POSIX_C_SOURCE=200809L)
set_target_properties(bionic-external-planner PROPERTIES C_STANDARD 11 C_STANDARD_REQUIRED ON
  RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
