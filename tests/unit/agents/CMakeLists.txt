hfc_unit_test(hfc_agents_test
  SOURCES virtual_agent_test.cpp neural_observer_test.cpp smoothed_differentiator_test.cpp
          introduction_function_test.cpp guidance_law_test.cpp position_controller_test.cpp
          attitude_controller_test.cpp uav_controller_test.cpp
  LIBS hfc_agents_core)
