# Layer 0: value types and text shared by every layer (the number formatter), header-only.
add_library(edbd_base INTERFACE)
target_include_directories(edbd_base INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})

# Layer 1: the engine library (no I/O, no CLI).
file(GLOB EDBD_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/core/*.cpp)
add_library(edbd_core STATIC ${EDBD_CORE_SOURCES})
# Values unchanged; lets the compiler vectorise the selects of the batched kernels. Its lane
# templates pass vectors only between always-inlined functions: the ABI notes would be noise.
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/core/contact_kernel.cpp PROPERTIES COMPILE_OPTIONS
                            "-fno-trapping-math;-Wno-psabi")
target_include_directories(edbd_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(edbd_core PUBLIC Eigen3::Eigen)
# The program version for provenance (core/version.hpp), written again at every build
# (core/write_version.cmake: git describe, else the project version).
set(EDBD_VERSION_ARGS -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DFALLBACK=${PROJECT_VERSION}
    -DIN=${CMAKE_CURRENT_SOURCE_DIR}/core/version.hpp.in
    -DOUT=${CMAKE_CURRENT_BINARY_DIR}/generated/core/version.hpp)
execute_process(COMMAND ${CMAKE_COMMAND} ${EDBD_VERSION_ARGS} -P ${CMAKE_CURRENT_SOURCE_DIR}/core/write_version.cmake)
add_custom_target(edbd_version
                  COMMAND ${CMAKE_COMMAND} ${EDBD_VERSION_ARGS} -P ${CMAKE_CURRENT_SOURCE_DIR}/core/write_version.cmake
                  BYPRODUCTS ${CMAKE_CURRENT_BINARY_DIR}/generated/core/version.hpp
                  COMMENT "Program version (git describe)")
add_dependencies(edbd_core edbd_version)
target_include_directories(edbd_core PUBLIC ${CMAKE_CURRENT_BINARY_DIR}/generated)

# Layer 1: the time-stepping Brownian dynamics engine (no I/O), beside the event-driven engine and
# sharing its box, particle state, cell list and random numbers.
file(GLOB EDBD_BD_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bd/*.cpp)
add_library(edbd_bd STATIC ${EDBD_BD_SOURCES})
target_link_libraries(edbd_bd PUBLIC edbd_core)

# Layer 2: theory: closed forms (header-only, standard library only) and the predictions made by
# Monte Carlo of the engine's collision rules (kinetic_cooling.cpp).
file(GLOB EDBD_THEORY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/theory/*.cpp)
add_library(edbd_theory STATIC ${EDBD_THEORY_SOURCES})
target_link_libraries(edbd_theory PUBLIC edbd_core)

# Layer 3: analysis library (observables of trajectories; no simulation code).
file(GLOB EDBD_ANALYSIS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/analysis/*.cpp)
add_library(edbd_analysis STATIC ${EDBD_ANALYSIS_SOURCES})
target_link_libraries(edbd_analysis PUBLIC edbd_base edbd_core edbd_theory)
find_package(PkgConfig REQUIRED)  # FFTW3 (analysis/structure_factor.cpp, S(k))
pkg_check_modules(FFTW3 REQUIRED IMPORTED_TARGET fftw3)
target_link_libraries(edbd_analysis PUBLIC PkgConfig::FFTW3)
find_package(GSL REQUIRED)  # fits (analysis/fits.cpp)
target_link_libraries(edbd_analysis PUBLIC GSL::gsl)

# Layer 2: command-line and config layer shared by the stage programs.
find_package(yaml-cpp REQUIRED)
file(GLOB EDBD_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp)
add_library(edbd_cli STATIC ${EDBD_CLI_SOURCES})
target_link_libraries(edbd_cli PUBLIC edbd_base edbd_core yaml-cpp)

# Layer 2: I/O (HDF5 state files, H5MD trajectories, extended XYZ export).
enable_language(C)  # FindHDF5 probes the C compiler wrapper
find_package(HDF5 REQUIRED COMPONENTS C)
file(GLOB EDBD_IO_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/io/*.cpp)
add_library(edbd_io STATIC ${EDBD_IO_SOURCES})
target_include_directories(edbd_io PUBLIC ${HDF5_C_INCLUDE_DIRS})
target_compile_definitions(edbd_io PUBLIC ${HDF5_C_DEFINITIONS})
target_link_libraries(edbd_io PUBLIC edbd_base edbd_core ${HDF5_C_LIBRARIES})

add_subdirectory(tools)
