# The in-process closed loop: the same core classes as the DDS processes, with no DDS.
add_library(hfc_simulation swarm_simulation.cpp step_pool.cpp)
find_package(Threads REQUIRED)
target_link_libraries(hfc_simulation PUBLIC hfc_swarm_plant hfc_uav_agent hfc_monitor_core Threads::Threads PRIVATE hfc_warnings)

add_executable(hfc_sim main.cpp)
target_link_libraries(hfc_sim PRIVATE hfc_simulation hfc_app hfc_recorder hfc_warnings)
hfc_program(hfc_sim)
