find_package(Catch2 2 REQUIRED)
include(Catch)

# One test executable per source layer; every TEST_CASE becomes its own CTest test.
foreach(layer core theory)
  file(GLOB layer_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${layer}/*.cpp)
  if(layer_tests)
    add_executable(test_${layer} ${CMAKE_CURRENT_SOURCE_DIR}/catch_main.cpp ${layer_tests})
    target_link_libraries(test_${layer} PRIVATE edbd_core edbd_theory Catch2::Catch2)
    catch_discover_tests(test_${layer} TEST_PREFIX "${layer}: " PROPERTIES TIMEOUT 900)
  endif()
endforeach()
