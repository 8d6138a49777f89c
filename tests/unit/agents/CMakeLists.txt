hfc_unit_test(hfc_agents_test
  SOURCES virtual_agent_test.cpp neural_observer_test.cpp smoothed_differentiator_test.cpp
          introduction_function_test.cpp guidance_law_test.cpp position_controller_test.cpp
          attitude_controller_test.cpp uav_controller_test.cpp neighbour_filter_test.cpp
  LIBS hfc_agents_core)
# UavAgent is tested on config/paper.yaml's agents (Scenario::agent_params).
hfc_unit_test(hfc_uav_agent_test SOURCES uav_agent_test.cpp LIBS hfc_uav_agent hfc_config)
# The agent's side of the lockstep protocol, with a fake clock.
hfc_unit_test(hfc_agent_lockstep_test SOURCES agent_lockstep_test.cpp LIBS hfc_agent_lockstep hfc_config)
# When a cut-off agent rebuilds its participant (agents/main.cpp), with a fake clock.
hfc_unit_test(hfc_rebuild_policy_test SOURCES rebuild_policy_test.cpp LIBS hfc_common)
if(HFC_BUILD_DDS)
  # Every field of the agent's samples in its IDL place, and back.
  hfc_unit_test(hfc_agent_messages_test SOURCES agent_messages_test.cpp LIBS hfc_agent_messages)
endif()
