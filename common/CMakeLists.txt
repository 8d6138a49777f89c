# Pure math shared by every process: no DDS, no I/O.
add_library(hfc_common formation_graph.cpp fault_model.cpp)
target_include_directories(hfc_common PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hfc_common PUBLIC Eigen3::Eigen hfc_cxx_standard PRIVATE hfc_warnings)

# A validated scenario (pure data).
add_library(hfc_scenario scenario.cpp discovery_servers.cpp)
target_link_libraries(hfc_scenario PUBLIC hfc_common hfc_agents_core hfc_airframe PRIVATE hfc_warnings)

# Loading scenarios from YAML, strictly.
add_library(hfc_config scenario_loader.cpp yaml_reader.cpp)
target_link_libraries(hfc_config PUBLIC hfc_scenario yaml-cpp PRIVATE hfc_warnings)

if(HFC_BUILD_DDS)
  # DDS participant and profile helpers: only the *_node adapters link this.
  add_library(hfc_dds dds/participant.cpp dds/register_types.cpp)
  target_link_libraries(hfc_dds PUBLIC hfc_idl hfc_scenario PRIVATE hfc_warnings)

  # Shared process plumbing (options, loading, logger, signals) of the DDS mains.
  add_library(hfc_app app/process_main.cpp)
  target_link_libraries(hfc_app PUBLIC hfc_config spdlog::spdlog CLI11::CLI11 PRIVATE hfc_warnings)
endif()
