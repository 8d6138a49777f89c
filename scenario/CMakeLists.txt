# The composition root: a validated scenario, and from it each class's own Params (the controllers',
# the agent's, the plant's, the command arbiter's).  It sits above agents/ and plant/, which never
# include it; the lockstep classes, the nodes and hfc_sim are built from it.
add_library(hfc_scenario scenario.cpp)
target_link_libraries(hfc_scenario PUBLIC hfc_common hfc_uav_agent hfc_swarm_plant PRIVATE hfc_warnings)

# Loading scenarios from YAML, strictly.
add_library(hfc_config scenario_loader.cpp yaml_reader.cpp)
target_link_libraries(hfc_config PUBLIC hfc_scenario yaml-cpp PRIVATE hfc_warnings)
