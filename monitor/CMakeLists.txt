# Formation metrics and run summary (pure).
add_library(hfc_monitor_core formation_metrics.cpp run_summary.cpp)
target_link_libraries(hfc_monitor_core PUBLIC hfc_common PRIVATE hfc_warnings)

# timeseries.csv and summary.json, written the same way by every runner.
add_library(hfc_recorder run_recorder.cpp)
target_link_libraries(hfc_recorder PUBLIC hfc_monitor_core PRIVATE hfc_warnings)
