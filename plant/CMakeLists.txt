# Eq (1) airframe model (pure).
add_library(hfc_airframe airframe.cpp)
target_link_libraries(hfc_airframe PUBLIC hfc_common PRIVATE hfc_warnings)

# Every airframe of the swarm, stepped together, and the command policy (pure; their own Params).
add_library(hfc_swarm_plant swarm_plant.cpp command_arbiter.cpp)
target_link_libraries(hfc_swarm_plant PUBLIC hfc_airframe PRIVATE hfc_warnings)

# The plant's side of the lockstep protocol (pure: no DDS, time passed in), built from a Scenario.
add_library(hfc_plant_lockstep plant_lockstep.cpp)
target_link_libraries(hfc_plant_lockstep PUBLIC hfc_swarm_plant hfc_scenario PRIVATE hfc_warnings)

if(HFC_BUILD_DDS)
  add_library(hfc_plant_node plant_node.cpp)
  target_link_libraries(hfc_plant_node PUBLIC hfc_scenario spdlog::spdlog
    PRIVATE hfc_plant_lockstep hfc_dds hfc_heartbeat nlohmann_json::nlohmann_json hfc_warnings)
  add_executable(hfc_plant main.cpp)
  target_link_libraries(hfc_plant PRIVATE hfc_plant_node hfc_app hfc_warnings)
  hfc_program(hfc_plant)
endif()
