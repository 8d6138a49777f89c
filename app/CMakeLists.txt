# What every program's main shares: options, loading the scenario, logger, signals, exit codes,
# provenance; and the heartbeat a node writes for healthchecks.

# The version and git commit, regenerated at every build (only rewritten when they change).
add_custom_target(hfc_version_gen
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DVERSION=${PROJECT_VERSION}
          -DOUT=${PROJECT_BINARY_DIR}/generated/version.cpp -P ${PROJECT_SOURCE_DIR}/cmake/version.cmake
  BYPRODUCTS ${PROJECT_BINARY_DIR}/generated/version.cpp
  COMMENT "version and git commit")

# A process's liveness for healthchecks (HFC_HEALTH_FILE); the nodes report to it.
add_library(hfc_heartbeat heartbeat.cpp)
target_include_directories(hfc_heartbeat PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hfc_heartbeat PUBLIC hfc_cxx_standard PRIVATE hfc_warnings)

add_library(hfc_app process_main.cpp realtime_scheduling.cpp ${PROJECT_BINARY_DIR}/generated/version.cpp)
add_dependencies(hfc_app hfc_version_gen)
target_link_libraries(hfc_app PUBLIC hfc_config hfc_heartbeat spdlog::spdlog CLI11::CLI11 nlohmann_json::nlohmann_json PRIVATE hfc_warnings)
