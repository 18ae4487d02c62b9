add_executable(edbd-bench bench.cpp)
target_link_libraries(edbd-bench PRIVATE edbd_core edbd_bd edbd_theory edbd_pipeline)
