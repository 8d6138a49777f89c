find_package(GTest REQUIRED)
include(GoogleTest)
add_subdirectory(unit)
add_subdirectory(integration)

# The layers of the tree: every #include of the sources points down (config -> plant -> agents -> plant,
# the monitor observing; the scenario above the laws it configures).
add_test(NAME layering COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/layering_test.py ${PROJECT_SOURCE_DIR})
set_tests_properties(layering PROPERTIES LABELS "fast")
