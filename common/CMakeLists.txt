# The lowest layer, shared by every process: pure math and plain data (no DDS, no I/O, no YAML).
add_library(hfc_common formation_graph.cpp fault_model.cpp discovery_servers.cpp shm_ports.cpp uav_list.cpp)
# Installed under include/hfc (cmake/install.cmake): "common/...", "agents/..." as in the source tree.
# Every folder's headers are included by their path from the source root; tests/layering_test.py
# fails on an include that points up the layers.
target_include_directories(hfc_common PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}> $<INSTALL_INTERFACE:include/hfc>)
target_link_libraries(hfc_common PUBLIC Eigen3::Eigen hfc_cxx_standard PRIVATE hfc_warnings)

if(HFC_BUILD_DDS)
  # DDS participant and profile helpers: only the *_node adapters link this.
  add_library(hfc_dds dds/participant.cpp)
  target_link_libraries(hfc_dds PUBLIC hfc_idl hfc_common PRIVATE hfc_warnings)
endif()
