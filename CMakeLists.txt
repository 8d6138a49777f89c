cmake_minimum_required(VERSION 3.22)
project(hfc VERSION 0.1.0 DESCRIPTION "Hierarchical formation control of a UAV swarm over DDS" LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(HFC_BUILD_TESTS "Build the test suite" ON)
option(HFC_BUILD_DDS "Build the DDS processes (needs Fast DDS 2.9)" ON)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(spdlog REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)

# Build options for our own code: C++20 and warnings as errors.
# Generated IDL code links only hfc_cxx_standard, so its warnings never fail the build.
add_library(hfc_cxx_standard INTERFACE)
target_compile_features(hfc_cxx_standard INTERFACE cxx_std_20)

add_library(hfc_warnings INTERFACE)
target_compile_options(hfc_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Werror)
target_link_libraries(hfc_warnings INTERFACE hfc_cxx_standard)

# Sanitizers for every target, generated code and tests included (scripts/test --sanitize): a report is fatal.
set(HFC_SANITIZE "" CACHE STRING "Sanitizers: address,undefined | thread | empty for none")
if(HFC_SANITIZE)
  if(NOT HFC_SANITIZE MATCHES "^(address,undefined|address|undefined|thread)$")
    message(FATAL_ERROR "HFC_SANITIZE='${HFC_SANITIZE}': use address,undefined, address, undefined or thread")
  endif()
  add_compile_options(-fsanitize=${HFC_SANITIZE} -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=${HFC_SANITIZE})
endif()

# Every program lands in build/bin, so hfc_launch finds its siblings next to itself.
function(hfc_program target)
  set_target_properties(${target} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
endfunction()

# Data flow: config -> plant -> agents -> plant, with the monitor observing.  The layers, lowest first:
# common/ (math, plain data) and idl/; the pure laws of plant/ and agents/; scenario/, the composition
# root that configures them; app/, every main's plumbing; then the lockstep classes and *_node adapters
# (in plant/, agents/, monitor/), sim/, launch/ and tools/.  tests/layering_test.py checks every include.
if(HFC_BUILD_DDS)
  add_subdirectory(idl)
endif()
add_subdirectory(common)
add_subdirectory(plant)
add_subdirectory(agents)
add_subdirectory(scenario)
add_subdirectory(app)
add_subdirectory(monitor)
add_subdirectory(sim)
add_subdirectory(launch)
add_subdirectory(tools)
add_subdirectory(bench)

# install() rules, the CMake package of the core libraries, man pages, completion, cpack -G DEB.
include(cmake/install.cmake)

if(HFC_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
