add_executable(edbd-demo demo.cpp)
target_link_libraries(edbd-demo PRIVATE edbd_core edbd_theory)
