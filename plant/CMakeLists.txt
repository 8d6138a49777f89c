# Eq (1) airframe model (pure).
add_library(hfc_airframe airframe.cpp)
target_link_libraries(hfc_airframe PUBLIC hfc_common PRIVATE hfc_warnings)

# Every airframe of a scenario, stepped together (pure).
add_library(hfc_swarm_plant swarm_plant.cpp)
target_link_libraries(hfc_swarm_plant PUBLIC hfc_airframe hfc_scenario PRIVATE hfc_warnings)
