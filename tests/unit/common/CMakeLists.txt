hfc_unit_test(hfc_common_test
  SOURCES saturation_test.cpp formation_graph_test.cpp formation_reference_test.cpp motor_mixer_test.cpp
          input_gain_test.cpp angle_trig_test.cpp fault_model_test.cpp discovery_servers_test.cpp
          shm_ports_test.cpp poll_latch_test.cpp uav_list_test.cpp
          write_retry_test.cpp end_of_run_test.cpp security_files_test.cpp owned_mutex_test.cpp
  LIBS hfc_common)
if(HFC_BUILD_DDS)
  # A real participant on UDP loopback, built from config/dds/hfc_profiles.xml.
  hfc_unit_test(hfc_participant_test SOURCES dds/participant_test.cpp LIBS hfc_dds)
endif()
