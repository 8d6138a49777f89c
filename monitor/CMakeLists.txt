# Formation metrics and run summary (pure).
add_library(hfc_monitor_core formation_metrics.cpp run_summary.cpp)
target_link_libraries(hfc_monitor_core PUBLIC hfc_common PRIVATE hfc_warnings)

# timeseries.csv and summary.json, written the same way by every runner.
add_library(hfc_recorder run_recorder.cpp)
target_link_libraries(hfc_recorder PUBLIC hfc_monitor_core PRIVATE hfc_warnings)

if(HFC_BUILD_DDS)
  add_library(hfc_monitor_node monitor_node.cpp)
  target_link_libraries(hfc_monitor_node PUBLIC hfc_scenario spdlog::spdlog PRIVATE hfc_recorder hfc_config hfc_dds hfc_warnings)
  add_executable(hfc_monitor main.cpp)
  target_link_libraries(hfc_monitor PRIVATE hfc_monitor_node hfc_app hfc_warnings)
  hfc_program(hfc_monitor)
endif()
