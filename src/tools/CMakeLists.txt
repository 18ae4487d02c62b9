# Layer 3: the pipeline stages over engine, I/O, analysis and the CLI layer.
file(GLOB EDBD_PIPELINE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/../pipeline/*.cpp)
add_library(edbd_pipeline STATIC ${EDBD_PIPELINE_SOURCES})
target_link_libraries(edbd_pipeline PUBLIC edbd_core edbd_bd edbd_theory edbd_io edbd_analysis edbd_cli)

# Layer 4: one short main per stage program.
foreach(stage init equilibrate produce export analyse theory config)
  add_executable(edbd-${stage} ${stage}.cpp)
  target_link_libraries(edbd-${stage} PRIVATE edbd_pipeline)
endforeach()

add_executable(edbd-demo demo.cpp)
target_link_libraries(edbd-demo PRIVATE edbd_core edbd_theory)
