# Formation metrics and run summary (pure).
add_library(hfc_monitor_core formation_metrics.cpp run_summary.cpp fault_report.cpp record_builder.cpp step_assembler.cpp
  swarm_status.cpp)
target_link_libraries(hfc_monitor_core PUBLIC hfc_common nlohmann_json::nlohmann_json PRIVATE hfc_warnings)

# A run's directory and files (timeseries.csv, summary.json, ...), written the same way by every runner.
add_library(hfc_recorder run_recorder.cpp run_directory.cpp)
target_link_libraries(hfc_recorder PUBLIC hfc_monitor_core PRIVATE hfc_warnings)

# The live console: a full-screen ncurses view on a TTY, plain lines elsewhere.
set(CURSES_NEED_NCURSES TRUE)
find_package(Curses REQUIRED)
add_library(hfc_console console_view.cpp)
target_include_directories(hfc_console SYSTEM PRIVATE ${CURSES_INCLUDE_DIRS})
target_link_libraries(hfc_console PUBLIC hfc_monitor_core PRIVATE ${CURSES_LIBRARIES} hfc_warnings)

if(HFC_BUILD_DDS)
  add_library(hfc_monitor_node monitor_node.cpp)
  target_link_libraries(hfc_monitor_node PUBLIC hfc_scenario spdlog::spdlog nlohmann_json::nlohmann_json
    PRIVATE hfc_recorder hfc_console hfc_dds hfc_heartbeat hfc_warnings)
  add_executable(hfc_monitor main.cpp)
  target_link_libraries(hfc_monitor PRIVATE hfc_monitor_node hfc_app hfc_recorder hfc_warnings)
  hfc_program(hfc_monitor)
endif()

# hfc_plot: the paper's figures and report.md from any run (Debian's python3-matplotlib).
configure_file(plot/hfc_plot.py ${PROJECT_BINARY_DIR}/bin/hfc_plot COPYONLY)
