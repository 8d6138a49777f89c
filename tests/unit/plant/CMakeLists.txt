hfc_unit_test(hfc_plant_test SOURCES airframe_test.cpp disturbance_test.cpp swarm_plant_test.cpp
          command_arbiter_test.cpp
  LIBS hfc_swarm_plant hfc_config)
