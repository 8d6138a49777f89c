# Installation and packaging (docs/install.md): `cmake --install build --prefix P` puts
#   P/bin                                  the programs
#   P/share/hfc/config                     the scenarios and config/dds/hfc_profiles.xml, as in the source tree,
#                                          so that a config's dds.profiles (relative to the file) still resolves
#   P/share/man/man1/*.1.gz                man pages, from each program's --help and --version (help2man)
#   P/share/bash-completion/completions/*  bash completion of each program's options
#   P/share/doc/hfc                        README.md and docs/ (the Markdown and its figures)
#   P/include/hfc, P/lib, P/lib/cmake/hfc  the pure core libraries as a CMake package: find_package(hfc)
# and `cpack -G DEB` in the build directory makes hfc_<version>_<arch>.deb (the programs) and
# hfc-dev_<version>_<arch>.deb (the libraries), with their Debian dependencies.
# Included last from the top-level CMakeLists.txt, once every target exists.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(HFC_RUNTIME_COMPONENT runtime)  # the package hfc
set(HFC_DEV_COMPONENT dev)          # the package hfc-dev

# --- Programs ----------------------------------------------------------------------------------------------
set(HFC_CXX_PROGRAMS hfc_sim hfc_scenario_program)  # targets; a program is named by its OUTPUT_NAME if set
if(HFC_BUILD_DDS)
  list(APPEND HFC_CXX_PROGRAMS hfc_plant hfc_agent hfc_monitor hfc_launch hfc_topic)
endif()
set(HFC_PY_PROGRAMS hfc_plot hfc_sweep)  # copied into build/bin by monitor/ and tools/
install(TARGETS ${HFC_CXX_PROGRAMS} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT ${HFC_RUNTIME_COMPONENT})
foreach(p ${HFC_PY_PROGRAMS})
  install(PROGRAMS ${PROJECT_BINARY_DIR}/bin/${p} DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT ${HFC_RUNTIME_COMPONENT})
endforeach()
install(PROGRAMS ${PROJECT_SOURCE_DIR}/scripts/hfc_health DESTINATION ${CMAKE_INSTALL_BINDIR}
        COMPONENT ${HFC_RUNTIME_COMPONENT})

# --- Configuration and docs --------------------------------------------------------------------------------
install(DIRECTORY ${PROJECT_SOURCE_DIR}/config/ DESTINATION ${CMAKE_INSTALL_DATADIR}/hfc/config
        COMPONENT ${HFC_RUNTIME_COMPONENT} FILES_MATCHING PATTERN "*.yaml" PATTERN "*.xml")
# README.md beside docs/ as in the source tree, so that its links (docs/*.md, docs/img/*.png) still resolve.
install(FILES ${PROJECT_SOURCE_DIR}/README.md DESTINATION ${CMAKE_INSTALL_DOCDIR} COMPONENT ${HFC_RUNTIME_COMPONENT})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/docs/ DESTINATION ${CMAKE_INSTALL_DOCDIR}/docs COMPONENT ${HFC_RUNTIME_COMPONENT}
        FILES_MATCHING PATTERN "*.md" PATTERN "*.png")

# --- Man pages (help2man, from --help and --version) and bash completion (from --help) ---------------------
set(HFC_MAN_DIR ${PROJECT_BINARY_DIR}/man)
set(HFC_COMPLETION_DIR ${PROJECT_BINARY_DIR}/completions)
file(MAKE_DIRECTORY ${HFC_MAN_DIR})
set(HFC_NAME_hfc_sim "in-process hierarchical formation control simulation of a UAV swarm (no DDS)")
set(HFC_NAME_hfc_plant "the airframes of a UAV swarm as a DDS process")
set(HFC_NAME_hfc_agent "one UAV's formation controller as a DDS process")
set(HFC_NAME_hfc_monitor "shows and records the formation errors of a running DDS swarm")
set(HFC_NAME_hfc_launch "runs the multi-process DDS swarm: plant, one agent per UAV, monitor")
set(HFC_NAME_hfc_topic "lists, echoes and measures the DDS topics of a running swarm")
set(HFC_NAME_hfc_plot "the figures of the paper and a report from a run")
set(HFC_NAME_hfc_sweep "runs hfc_sim over a grid of parameters and seeds, into one CSV and plots")
set(HFC_NAME_hfc_scenario "writes a seeded scenario for N UAVs (formation, graph, airframes) that extends config/paper.yaml")

# The program's file name (hfc_scenario for the target hfc_scenario_program): man page and completion.
function(hfc_program_name target out)
  set(name ${target})
  if(TARGET ${target})
    get_target_property(o ${target} OUTPUT_NAME)
    if(o)
      set(name ${o})
    endif()
  endif()
  set(${out} ${name} PARENT_SCOPE)
endfunction()

set(HFC_ALL_PROGRAM_FILES)
set(HFC_ALL_PROGRAM_DEPENDS)
foreach(p ${HFC_CXX_PROGRAMS})
  list(APPEND HFC_ALL_PROGRAM_FILES $<TARGET_FILE:${p}>)
  list(APPEND HFC_ALL_PROGRAM_DEPENDS ${p})
endforeach()
foreach(p ${HFC_PY_PROGRAMS})
  list(APPEND HFC_ALL_PROGRAM_FILES ${PROJECT_BINARY_DIR}/bin/${p})
  list(APPEND HFC_ALL_PROGRAM_DEPENDS ${PROJECT_BINARY_DIR}/bin/${p})
endforeach()

find_program(HELP2MAN help2man)
find_program(GZIP gzip)
set(HFC_MAN_PAGES)
if(HELP2MAN AND GZIP)
  foreach(target ${HFC_CXX_PROGRAMS} ${HFC_PY_PROGRAMS})
    hfc_program_name(${target} p)
    if(TARGET ${target})
      set(exe $<TARGET_FILE:${target}>)
      set(dep ${target})
    else()
      set(exe ${PROJECT_BINARY_DIR}/bin/${p})
      set(dep ${exe})
    endif()
    if(p STREQUAL "hfc_topic" OR p IN_LIST HFC_PY_PROGRAMS)
      # hfc_topic's subcommands as sections of their own, argparse's usage as a SYNOPSIS (tools/man_help.py),
      # through a wrapper named after the program, since help2man names the page after the file it runs.
      set(wrapper ${HFC_MAN_DIR}/wrap/${p})
      file(GENERATE OUTPUT ${wrapper} CONTENT "#!/bin/sh\nexec /usr/bin/python3 ${PROJECT_SOURCE_DIR}/tools/man_help.py ${exe} \"$@\"\n"
           FILE_PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE WORLD_READ WORLD_EXECUTE)
      set(exe ${wrapper})
      list(APPEND dep ${PROJECT_SOURCE_DIR}/tools/man_help.py)
    endif()
    # --version-string: the page's footer names the release, not the build's git commit.
    add_custom_command(
      OUTPUT ${HFC_MAN_DIR}/${p}.1.gz
      COMMAND ${CMAKE_COMMAND} -E env LC_ALL=C COLUMNS=100
              ${HELP2MAN} --no-info --section=1 --name=${HFC_NAME_${p}} --version-string=${PROJECT_VERSION}
              --output=${HFC_MAN_DIR}/${p}.1 ${exe}
      COMMAND ${GZIP} -9nf ${HFC_MAN_DIR}/${p}.1
      DEPENDS ${dep}
      COMMENT "help2man: ${p}.1"
      VERBATIM)
    list(APPEND HFC_MAN_PAGES ${HFC_MAN_DIR}/${p}.1.gz)
  endforeach()
  add_custom_target(hfc_man ALL DEPENDS ${HFC_MAN_PAGES})
  install(FILES ${HFC_MAN_PAGES} DESTINATION ${CMAKE_INSTALL_MANDIR}/man1 COMPONENT ${HFC_RUNTIME_COMPONENT})
else()
  message(WARNING "help2man or gzip not found (scripts/setup installs them): no man pages")
endif()

set(HFC_COMPLETIONS)
foreach(target ${HFC_CXX_PROGRAMS} ${HFC_PY_PROGRAMS})
  hfc_program_name(${target} p)
  list(APPEND HFC_COMPLETIONS ${HFC_COMPLETION_DIR}/${p})
endforeach()
add_custom_command(
  OUTPUT ${HFC_COMPLETIONS}
  COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/tools/gen_completion.py ${HFC_COMPLETION_DIR} ${HFC_ALL_PROGRAM_FILES}
  DEPENDS ${HFC_ALL_PROGRAM_DEPENDS} ${PROJECT_SOURCE_DIR}/tools/gen_completion.py
  COMMENT "bash completion of ${HFC_CXX_PROGRAMS} ${HFC_PY_PROGRAMS}"
  VERBATIM)
add_custom_target(hfc_completion ALL DEPENDS ${HFC_COMPLETIONS})
install(FILES ${HFC_COMPLETIONS} DESTINATION ${CMAKE_INSTALL_DATADIR}/bash-completion/completions
        COMPONENT ${HFC_RUNTIME_COMPONENT})

# --- The core libraries as a CMake package (find_package(hfc)) ---------------------------------------------
# The control laws (agents/), the airframe model and the swarm plant (plant/), the shared math (common/),
# and the composition root above them: the Scenario (scenario/) and its strict YAML loader.  No DDS, spdlog or I/O beyond the loader.
# Imported as hfc::agents_core, hfc::uav_agent, hfc::airframe, hfc::swarm_plant, hfc::common,
# hfc::scenario, hfc::config.  hfc_warnings and hfc_cxx_standard come along as build settings: the
# libraries link hfc_warnings privately (LINK_ONLY, so no -Werror reaches a consumer), and
# hfc_cxx_standard asks for C++20.
set(HFC_EXPORTED_LIBS hfc_common hfc_scenario hfc_config hfc_agents_core hfc_uav_agent hfc_airframe hfc_swarm_plant)
foreach(lib ${HFC_EXPORTED_LIBS})
  string(REGEX REPLACE "^hfc_" "" short ${lib})
  set_target_properties(${lib} PROPERTIES EXPORT_NAME ${short})
endforeach()
set_target_properties(hfc_cxx_standard PROPERTIES EXPORT_NAME cxx_standard)
set_target_properties(hfc_warnings PROPERTIES EXPORT_NAME warnings)
install(TARGETS ${HFC_EXPORTED_LIBS} hfc_cxx_standard hfc_warnings EXPORT hfcTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT ${HFC_DEV_COMPONENT}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/hfc)

# The public headers of those libraries (what their headers include, and the header-only math they use),
# under include/hfc so that "common/uav_state.hpp" never lands in /usr/include/common.
set(HFC_PUBLIC_HEADERS
  common/airframe_params.hpp common/angle_trig.hpp common/config_error.hpp common/discovery_servers.hpp
  common/eigen_types.hpp common/fault_model.hpp common/formation_graph.hpp common/formation_reference.hpp
  common/input_gain.hpp common/motor_mixer.hpp common/saturation.hpp common/uav_state.hpp common/dds/dds_config.hpp
  scenario/scenario.hpp scenario/scenario_loader.hpp
  agents/attitude_controller.hpp agents/guidance_law.hpp agents/introduction_function.hpp
  agents/neighbour_filter.hpp agents/neural_observer.hpp agents/position_controller.hpp
  agents/smoothed_differentiator.hpp agents/uav_agent.hpp agents/uav_controller.hpp agents/virtual_agent.hpp
  plant/airframe.hpp plant/command_arbiter.hpp plant/disturbance.hpp plant/swarm_plant.hpp)
foreach(h ${HFC_PUBLIC_HEADERS})
  get_filename_component(dir ${h} DIRECTORY)
  install(FILES ${PROJECT_SOURCE_DIR}/${h} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/hfc/${dir} COMPONENT ${HFC_DEV_COMPONENT})
endforeach()

set(HFC_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/hfc)
install(EXPORT hfcTargets NAMESPACE hfc:: DESTINATION ${HFC_CMAKE_DIR} COMPONENT ${HFC_DEV_COMPONENT})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/hfcConfig.cmake.in ${PROJECT_BINARY_DIR}/cmake/hfcConfig.cmake
                              INSTALL_DESTINATION ${HFC_CMAKE_DIR} PATH_VARS CMAKE_INSTALL_DATADIR)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/cmake/hfcConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/cmake/hfcConfig.cmake ${PROJECT_BINARY_DIR}/cmake/hfcConfigVersion.cmake
        DESTINATION ${HFC_CMAKE_DIR} COMPONENT ${HFC_DEV_COMPONENT})

# --- Debian packages (cpack -G DEB) ------------------------------------------------------------------------
set(CPACK_PACKAGE_NAME hfc)
set(CPACK_PACKAGE_VENDOR "hfc")
set(CPACK_PACKAGE_CONTACT "hfc maintainers <hfc@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "${PROJECT_DESCRIPTION}")
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEB_COMPONENT_INSTALL ON)
set(CPACK_COMPONENTS_ALL ${HFC_RUNTIME_COMPONENT} ${HFC_DEV_COMPONENT})
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_STRIP_FILES ON)  # the programs' symbol tables (install(TARGETS) strips executables only, not the .a)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
# The programs' shared libraries (Fast DDS, yaml-cpp, spdlog, fmt, ncurses, libstdc++) come from
# dpkg-shlibdeps; the Python tools' interpreter and modules are named here.
set(CPACK_DEBIAN_RUNTIME_PACKAGE_NAME hfc)
set(CPACK_DEBIAN_RUNTIME_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_RUNTIME_PACKAGE_DEPENDS "python3, python3-matplotlib, python3-numpy")
set(CPACK_DEBIAN_RUNTIME_PACKAGE_RECOMMENDS "fastdds-tools, bash-completion, man-db")
# The extended descriptions (the synopsis is CPACK_PACKAGE_DESCRIPTION_SUMMARY, or the dev one below). CPack
# indents each line by one space; a second space would make a line verbatim.
set(CPACK_DEBIAN_RUNTIME_DESCRIPTION
    "The in-process simulation, the DDS plant, agent, monitor and launcher, hfc_topic,\nhfc_plot and hfc_sweep, with the Section 4 scenarios and the loopback-only Fast DDS profiles.")
set(CPACK_DEBIAN_DEV_PACKAGE_NAME hfc-dev)
set(CPACK_DEBIAN_DEV_PACKAGE_SECTION libdevel)
set(CPACK_DEBIAN_DEV_PACKAGE_DEPENDS "libeigen3-dev (>= 3.4), libyaml-cpp-dev, cmake (>= 3.22)")
set(CPACK_DEBIAN_DEV_DESCRIPTION
    "The control laws, airframe model and swarm plant as static libraries with a CMake package:\nfind_package(hfc) gives hfc::uav_agent, hfc::swarm_plant, hfc::config and the rest.")
include(CPack)
cpack_add_component(${HFC_RUNTIME_COMPONENT} DISPLAY_NAME "hfc programs")
cpack_add_component(${HFC_DEV_COMPONENT} DISPLAY_NAME "hfc core libraries")
