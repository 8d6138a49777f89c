add_executable(hfc_paper_scenario_test paper_scenario_test.cpp)
target_link_libraries(hfc_paper_scenario_test PRIVATE hfc_simulation hfc_config GTest::gtest_main hfc_warnings)
target_compile_definitions(hfc_paper_scenario_test PRIVATE HFC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(hfc_paper_scenario_test PROPERTIES LABELS fast TIMEOUT 300)

# hfc_sim as a user runs it: files, exit codes, messages.
add_test(NAME hfc_sim_cli COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/hfc_sim_cli_test.sh $<TARGET_FILE:hfc_sim> ${PROJECT_SOURCE_DIR})
set_tests_properties(hfc_sim_cli PROPERTIES LABELS "integration;fast" TIMEOUT 120)

# Bad input and interrupted runs through every program: exit 2 with a message, never an abort; runs that
# never destroy their inputs; a seeded fuzz of the programs.
add_test(NAME bad_input COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/bad_input_test.py ${PROJECT_BINARY_DIR}/bin
         ${PROJECT_SOURCE_DIR})
set_tests_properties(bad_input PROPERTIES LABELS "integration;fast" TIMEOUT 300)
if(NOT HFC_BUILD_DDS)
  set_tests_properties(bad_input PROPERTIES ENVIRONMENT HFC_WITHOUT_DDS=1)
endif()

# The multi-process DDS swarm, end to end: each test on its own DDS domain, in a private /dev/shm.
if(HFC_BUILD_DDS)
  set(HFC_SWARM_TEST /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/dds/swarm_test.py ${PROJECT_BINARY_DIR}/bin)
  function(hfc_swarm_test name domain timeout)
    add_test(NAME dds_${name} COMMAND ${HFC_SWARM_TEST} ${domain} ${ARGN})
    set_tests_properties(dds_${name} PROPERTIES LABELS "integration;dds" TIMEOUT ${timeout} RUN_SERIAL TRUE)
  endfunction()
  hfc_swarm_test(equality_shm 101 900 equality shm)
  hfc_swarm_test(equality_udp 102 900 equality udp)
  hfc_swarm_test(missing_agent 103 120 missing_agent)
  hfc_swarm_test(ctrl_c 104 120 ctrl_c)
  hfc_swarm_test(sockets_udp 105 120 sockets udp)
  hfc_swarm_test(sockets_shm 106 120 sockets shm)
  hfc_swarm_test(realtime 107 180 realtime)
  hfc_swarm_test(manual_agent 108 180 manual_agent)
  hfc_swarm_test(paper120 109 2400 paper120)
  hfc_swarm_test(tui 110 240 tui)
  hfc_swarm_test(line_view 111 180 line_view)
  hfc_swarm_test(faults_equality_shm 112 900 equality shm config/faults/mixed.yaml)
  hfc_swarm_test(faults_equality_udp 113 900 equality udp config/faults/mixed.yaml)
  hfc_swarm_test(kill_restart 114 1200 kill_restart)
  # Agent containers (hfc_agent --uavs): the paper's ring in one process, and the bidirectional ring
  # split 4 + 2 (cycles of the graph within a process and across), each equal to hfc_sim.
  hfc_swarm_test(containers_shm 122 900 equality shm config/paper.yaml 6)
  hfc_swarm_test(containers_udp 123 900 equality udp config/paper_bidirectional.yaml 4)
  # Issue 12: 100 generated UAVs in 4 agent processes of 25 (SHM, the monitor recording), 20 s, equal to hfc_sim.
  hfc_swarm_test(scale_100 127 900 scale)
  # dds.batched_lockstep (one state sample per step, one command sample per agent process and round): the
  # 100 UAVs in containers of 25, every fault kind in containers of 3, UDP with one process per UAV (each
  # agent a link of its own), and an agent killed and restarted; each equal to hfc_sim or rejoined.
  hfc_swarm_test(batched_scale_100 145 900 scale 100 25 batched)
  hfc_swarm_test(batched_faults_shm 146 900 equality shm config/faults/mixed.yaml 3 batched)
  hfc_swarm_test(batched_udp 147 900 equality udp config/paper_bidirectional.yaml 1 batched)
  hfc_swarm_test(batched_kill_restart 148 600 kill_restart batched)
  set_tests_properties(dds_batched_kill_restart PROPERTIES ENVIRONMENT HFC_KILL_RESTART_DURATION=40)
  hfc_swarm_test(hostile 115 300 hostile)
  hfc_swarm_test(monitor_pause 117 300 monitor_pause)
  hfc_swarm_test(plant_pause 118 900 plant_pause)
  # The same with the agents in 2 processes of 3: each shared participant rebuilt as one.
  hfc_swarm_test(plant_pause_containers 128 900 plant_pause 3)
  hfc_swarm_test(diverged 121 300 diverged)
  hfc_swarm_test(secure 124 900 secure)
  hfc_swarm_test(hostile_secure 126 300 hostile_secure)
  # Several "hosts": network namespaces the tests create and remove (skipped, code 77, without root).
  set(HFC_NETNS_TEST /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/dds/netns_test.py ${PROJECT_BINARY_DIR}/bin)
  foreach(netns_case multihost:116 netloss:120 netfaults:119 secure_multihost:125 generated:129)
    string(REPLACE ":" ";" parts ${netns_case})
    list(GET parts 0 case)
    list(GET parts 1 domain)
    add_test(NAME dds_netns_${case} COMMAND ${HFC_NETNS_TEST} ${domain} ${case})
    set_tests_properties(dds_netns_${case} PROPERTIES LABELS "integration;dds;netns" TIMEOUT 1500 RUN_SERIAL TRUE
                         SKIP_RETURN_CODE 77)
  endforeach()
endif()

add_test(NAME hfc_plot COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/plot_test.sh ${PROJECT_BINARY_DIR}/bin ${PROJECT_SOURCE_DIR})
set_tests_properties(hfc_plot PROPERTIES LABELS "integration;fast" TIMEOUT 300)

# The test tool that publishes hostile samples at a running swarm (dds_hostile).
if(HFC_BUILD_DDS)
  add_executable(hfc_hostile dds/hostile_publisher.cpp)
  target_link_libraries(hfc_hostile PRIVATE hfc_dds hfc_app hfc_warnings)
  hfc_program(hfc_hostile)
endif()

# docker/: compose files accepted by docker-compose and consistent with config/paper.yaml (no engine needed).
add_test(NAME docker_compose COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/docker_test.py)
set_tests_properties(docker_compose PROPERTIES LABELS "integration;fast" TIMEOUT 120)
# hfc_compose: bundles for the paper's scenario and a generated 12-UAV one with security, checked with
# docker-compose config (no engine); the refusals.
add_test(NAME hfc_compose COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/compose_gen_test.py ${PROJECT_BINARY_DIR}/bin
         ${PROJECT_SOURCE_DIR})
set_tests_properties(hfc_compose PROPERTIES LABELS "integration;fast" TIMEOUT 300)
# The compose demo in a real Docker engine (docs/docker.md): engine, base image, the image from this build,
# three flights under compose compared with hfc_sim.  Installs docker.io and starts dockerd as root where none
# answers; skipped (77) where no engine can be had.  Serial: it starts a daemon and 9 containers.
if(HFC_BUILD_DDS)
  add_test(NAME docker_engine COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/docker_engine_test.py ${PROJECT_BINARY_DIR})
  set_tests_properties(docker_engine PROPERTIES LABELS "integration;docker" TIMEOUT 2400 RUN_SERIAL TRUE
                       SKIP_RETURN_CODE 77)
endif()

# tools/ (docs/tools.md): hfc_topic against a running swarm on its own domain, hfc_sweep on a 3 x 2 grid.
if(HFC_BUILD_DDS)
  add_test(NAME dds_topic COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/dds/topic_test.py ${PROJECT_BINARY_DIR}/bin 140)
  set_tests_properties(dds_topic PROPERTIES LABELS "integration;dds" TIMEOUT 240 RUN_SERIAL TRUE)
endif()
add_test(NAME hfc_sweep COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/sweep_test.py ${PROJECT_BINARY_DIR}/bin
         ${PROJECT_SOURCE_DIR})
set_tests_properties(hfc_sweep PROPERTIES LABELS "integration;fast" TIMEOUT 180)
# hfc_scenario: generated scenarios for N = 6, 12, 25 and every graph kind flown by hfc_sim, repeatability,
# refusals; an N = 12 flight that settles (its figures printed) and hfc_sim's steps/s at N = 100 (printed).
add_test(NAME hfc_scenario COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/scenario_gen_test.py ${PROJECT_BINARY_DIR}/bin
         ${PROJECT_SOURCE_DIR})
set_tests_properties(hfc_scenario PROPERTIES LABELS "integration;fast" TIMEOUT 600)

# Installation (docs/install.md): cmake --install into a temporary prefix, everything run from there, man pages
# rendered, completion exercised, an outside project built against it (tests/consumer); cpack -G DEB and the
# packages' contents.  The install case opens one participant, on domain 141.
if(HFC_BUILD_DDS)
  set(HFC_INSTALL_TEST /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/install_test.py ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR} 141)
  add_test(NAME install_prefix COMMAND ${HFC_INSTALL_TEST} install)
  add_test(NAME package_deb COMMAND ${HFC_INSTALL_TEST} package)
  set_tests_properties(install_prefix package_deb PROPERTIES LABELS "integration;install" TIMEOUT 300)
endif()
