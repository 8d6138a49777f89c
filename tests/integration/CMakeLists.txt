add_executable(hfc_paper_scenario_test paper_scenario_test.cpp)
target_link_libraries(hfc_paper_scenario_test PRIVATE hfc_simulation hfc_config GTest::gtest_main hfc_warnings)
target_compile_definitions(hfc_paper_scenario_test PRIVATE HFC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(hfc_paper_scenario_test PROPERTIES LABELS integration TIMEOUT 300)

# hfc_sim as a user runs it: files, exit codes, messages.
add_test(NAME hfc_sim_cli COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/hfc_sim_cli_test.sh $<TARGET_FILE:hfc_sim> ${PROJECT_SOURCE_DIR})
set_tests_properties(hfc_sim_cli PROPERTIES LABELS integration TIMEOUT 120)
