hfc_unit_test(hfc_monitor_test
  SOURCES formation_metrics_test.cpp run_summary_test.cpp run_recorder_test.cpp console_view_test.cpp
          step_assembler_test.cpp fault_report_test.cpp swarm_status_test.cpp console_pacer_test.cpp
  LIBS hfc_recorder hfc_console)
