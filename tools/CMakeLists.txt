# Tools for a running swarm and for many runs (docs/tools.md).

# hfc_topic's pure parts: the topic catalog, the rendering of samples, the rate meter, the discovery table.
add_library(hfc_topic_core topic_catalog.cpp sample_record.cpp rate_meter.cpp topic_table.cpp)
target_include_directories(hfc_topic_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hfc_topic_core PUBLIC hfc_cxx_standard PRIVATE nlohmann_json::nlohmann_json hfc_warnings)

if(HFC_BUILD_DDS)
  # The DDS shell: IDL samples to records, one reader per topic, the discovery listener.
  add_library(hfc_topic_dds sample_decoder.cpp topic_reader.cpp topic_discovery.cpp)
  target_link_libraries(hfc_topic_dds PUBLIC hfc_topic_core hfc_dds hfc_scenario PRIVATE hfc_warnings)
  add_executable(hfc_topic topic_main.cpp)
  target_link_libraries(hfc_topic PRIVATE hfc_topic_dds hfc_app hfc_warnings)
  hfc_program(hfc_topic)
endif()

# hfc_scenario: a scenario for N UAVs that extends config/paper.yaml.  Its pure part (formation, graph
# and Lemma 1, airframes, initial positions, the YAML text); the program's target is hfc_scenario_program,
# since hfc_scenario is the Scenario library's (scenario/).
add_library(hfc_scenario_generator scenario_generator.cpp)
target_include_directories(hfc_scenario_generator PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hfc_scenario_generator PUBLIC hfc_common PRIVATE hfc_warnings)
add_executable(hfc_scenario_program scenario_main.cpp)
set_target_properties(hfc_scenario_program PROPERTIES OUTPUT_NAME hfc_scenario)
target_link_libraries(hfc_scenario_program PRIVATE hfc_scenario_generator hfc_app hfc_warnings)
hfc_program(hfc_scenario_program)

# hfc_sweep: hfc_sim over a grid of --set values and seeds (Debian's python3-matplotlib).
configure_file(hfc_sweep.py ${PROJECT_BINARY_DIR}/bin/hfc_sweep @ONLY
               FILE_PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE WORLD_READ WORLD_EXECUTE)

# hfc_credentials: DDS Security credentials for a scenario's swarm (Debian's openssl and python3-yaml).
configure_file(hfc_credentials.py ${PROJECT_BINARY_DIR}/bin/hfc_credentials COPYONLY
               FILE_PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE WORLD_READ WORLD_EXECUTE)

# hfc_compose: a docker-compose bundle for any scenario (agent containers, DDS Security; python3-yaml).
configure_file(hfc_compose.py ${PROJECT_BINARY_DIR}/bin/hfc_compose COPYONLY
               FILE_PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE WORLD_READ WORLD_EXECUTE)
