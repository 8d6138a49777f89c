# The control laws of one UAV (pure): Eqs (10)-(43) and Algorithm 1.
add_library(hfc_agents_core
  attitude_controller.cpp
  guidance_law.cpp
  neighbour_filter.cpp
  neural_observer.cpp
  position_controller.cpp
  smoothed_differentiator.cpp
  uav_controller.cpp
  virtual_agent.cpp)
target_link_libraries(hfc_agents_core PUBLIC hfc_common PRIVATE hfc_warnings)

# One agent as both runners use it: the controller, its neighbour filter and the state-link policy,
# from its own Params (Scenario::agent_params builds them).
add_library(hfc_uav_agent uav_agent.cpp)
target_link_libraries(hfc_uav_agent PUBLIC hfc_agents_core PRIVATE hfc_warnings)

# The agent's side of the lockstep protocol (pure: no DDS, time passed in), built from a Scenario.
add_library(hfc_agent_lockstep agent_lockstep.cpp)
target_link_libraries(hfc_agent_lockstep PUBLIC hfc_uav_agent hfc_scenario PRIVATE hfc_warnings)

if(HFC_BUILD_DDS)
  # The agent's samples in the IDL types and back (no DDS entity).
  add_library(hfc_agent_messages agent_messages.cpp)
  target_link_libraries(hfc_agent_messages PUBLIC hfc_agent_lockstep hfc_idl PRIVATE hfc_warnings)
  add_library(hfc_agent_node agent_node.cpp lockstep_batch_link.cpp)
  # lockstep_batch_link.hpp, which the container's main uses, names the lockstep and IDL types.
  target_link_libraries(hfc_agent_node PUBLIC hfc_scenario spdlog::spdlog hfc_agent_lockstep hfc_dds hfc_idl
                        PRIVATE hfc_agent_messages hfc_heartbeat hfc_warnings)
  add_executable(hfc_agent main.cpp)
  target_link_libraries(hfc_agent PRIVATE hfc_agent_node hfc_app hfc_warnings)
  hfc_program(hfc_agent)
endif()
