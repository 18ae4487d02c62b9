# Layer 0: hard-sphere theory (closed forms used by tests and analysis), header-only.
add_library(edbd_theory INTERFACE)
target_include_directories(edbd_theory INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})

# Layer 1: the engine library (no I/O, no CLI).
file(GLOB EDBD_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/core/*.cpp)
add_library(edbd_core STATIC ${EDBD_CORE_SOURCES})
target_include_directories(edbd_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(edbd_core PUBLIC Eigen3::Eigen)
configure_file(${CMAKE_CURRENT_SOURCE_DIR}/core/version.hpp.in
               ${CMAKE_CURRENT_BINARY_DIR}/generated/core/version.hpp @ONLY)
target_include_directories(edbd_core PUBLIC ${CMAKE_CURRENT_BINARY_DIR}/generated)

add_subdirectory(tools)
