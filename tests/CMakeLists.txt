find_package(Catch2 2 REQUIRED)
include(Catch)

# Catch2's runner (CATCH_CONFIG_MAIN: the whole single-header implementation, the slowest file of
# the build, about 25 s of CPU) is compiled once and linked into every test executable.
add_library(edbd_catch_main OBJECT ${CMAKE_CURRENT_SOURCE_DIR}/catch_main.cpp)
target_link_libraries(edbd_catch_main PUBLIC Catch2::Catch2)

# Every TEST_CASE of `target` becomes its own CTest test "<prefix>: <name>"; those tagged [slow]
# (more than about 10 s on an idle machine) get the CTest label "slow", so that `ctest -LE slow`
# is the quick loop (docs/architecture.md, Conventions). Catch2 2 has no tags-as-labels: the
# tagged and untagged tests are discovered apart. Catch2 2 has no SKIP either: a test that cannot
# run here (e.g. it needs to mount a tmpfs) says WARN("skipped: <why>") and returns, which CTest
# reports as skipped.
function(edbd_discover_tests target prefix timeout sources)
  set(slow FALSE)
  foreach(source ${sources})
    file(STRINGS ${source} tagged REGEX "\\[slow\\]")
    if(tagged)
      set(slow TRUE)
    endif()
  endforeach()
  if(slow)
    catch_discover_tests(${target} TEST_PREFIX "${prefix}: " TEST_SPEC "~[slow]"
                         PROPERTIES TIMEOUT ${timeout} SKIP_REGULAR_EXPRESSION "skipped: ")
    catch_discover_tests(${target} TEST_PREFIX "${prefix}: " TEST_SPEC "[slow]"
                         PROPERTIES TIMEOUT ${timeout} LABELS slow SKIP_REGULAR_EXPRESSION "skipped: ")
  else()
    catch_discover_tests(${target} TEST_PREFIX "${prefix}: "
                         PROPERTIES TIMEOUT ${timeout} SKIP_REGULAR_EXPRESSION "skipped: ")
  endif()
endfunction()

# One test executable per source layer.
foreach(layer base core bd theory cli io analysis)
  file(GLOB layer_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${layer}/*.cpp)
  if(layer_tests)
    add_executable(test_${layer} ${layer_tests})
    target_link_libraries(test_${layer} PRIVATE edbd_core edbd_theory edbd_catch_main)
    target_include_directories(test_${layer} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})  # support/*.hpp
    edbd_discover_tests(test_${layer} ${layer} 900 "${layer_tests}")
  endif()
endforeach()
if(TARGET test_bd)
  target_link_libraries(test_bd PRIVATE edbd_bd)
endif()
if(TARGET test_analysis)
  target_link_libraries(test_analysis PRIVATE edbd_analysis)
endif()
if(TARGET test_cli)
  target_link_libraries(test_cli PRIVATE edbd_cli)
endif()
if(TARGET test_io)
  target_link_libraries(test_io PRIVATE edbd_io)
  # MDAnalysis (Debian's python3-mdanalysis) reads an H5MD file written by test_io; skipped (77)
  # when /usr/bin/python3 lacks MDAnalysis or h5py.
  add_test(NAME "io: MDAnalysis reads the H5MD trajectory"
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/io/check_mdanalysis.py
                   $<TARGET_FILE:test_io> ${CMAKE_CURRENT_BINARY_DIR}/io_mdanalysis_sample.h5md)
  set_tests_properties("io: MDAnalysis reads the H5MD trajectory" PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)
endif()

# Tool-level tests of the stage programs (run as child processes; see tests/tools/tool_runner.hpp).
file(GLOB tools_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tools/*.cpp)
if(tools_tests AND TARGET edbd-init AND TARGET edbd-equilibrate AND TARGET edbd-produce)
  add_executable(test_tools ${tools_tests})
  target_link_libraries(test_tools PRIVATE edbd_pipeline edbd_io edbd_cli edbd_catch_main)
  target_compile_definitions(test_tools PRIVATE
    EDBD_INIT_PROGRAM="$<TARGET_FILE:edbd-init>"
    EDBD_EQUILIBRATE_PROGRAM="$<TARGET_FILE:edbd-equilibrate>"
    EDBD_PRODUCE_PROGRAM="$<TARGET_FILE:edbd-produce>"
    EDBD_ANALYSE_PROGRAM="$<TARGET_FILE:edbd-analyse>"
    EDBD_EXPORT_PROGRAM="$<TARGET_FILE:edbd-export>"
    EDBD_THEORY_PROGRAM="$<TARGET_FILE:edbd-theory>")
  add_dependencies(test_tools edbd-init edbd-equilibrate edbd-produce edbd-analyse edbd-export edbd-theory)
  edbd_discover_tests(test_tools tools 300 "${tools_tests}")
endif()

# Reference data (analysis/reference/*.yaml): schema, loader and checker; Debian's python3 as for
# the MDAnalysis test above (it has PyYAML and jsonschema).
add_test(NAME "reference: schema and loader"
         COMMAND /usr/bin/python3 -B -m unittest discover -s ${PROJECT_SOURCE_DIR}/analysis/tests -v)
set_tests_properties("reference: schema and loader" PROPERTIES TIMEOUT 300)

# The layer rule of docs/architecture.md (which src folder may include which), and the check itself
# on trees that break it.
add_test(NAME "layers: every include in src/ follows docs/architecture.md"
         COMMAND /usr/bin/python3 -B ${CMAKE_CURRENT_SOURCE_DIR}/layers/check_layers.py
                 ${PROJECT_SOURCE_DIR}/docs/architecture.md ${PROJECT_SOURCE_DIR}/src)
add_test(NAME "layers: the check fails on an include across the layers"
         COMMAND /usr/bin/python3 -B -m unittest discover -s ${CMAKE_CURRENT_SOURCE_DIR}/layers -p "test_*.py" -v)
set_tests_properties("layers: every include in src/ follows docs/architecture.md"
                     "layers: the check fails on an include across the layers" PROPERTIES TIMEOUT 60)

# The SLURM profile's status command against stand-in sacct and scontrol (every job state).
add_test(NAME "cluster: status command maps every SLURM job state"
         COMMAND /usr/bin/python3 -B -m unittest discover -s ${CMAKE_CURRENT_SOURCE_DIR}/cluster -p "test_*.py" -v)
set_tests_properties("cluster: status command maps every SLURM job state" PROPERTIES TIMEOUT 300)

# The cost model's fit on synthetic jobs of known cost (tests/workflow/test_calibrate_cost.py).
add_test(NAME "workflow: cost model fit recovers known coefficients, keeps hand-set ones"
         COMMAND /usr/bin/python3 -B -m unittest discover -s ${CMAKE_CURRENT_SOURCE_DIR}/workflow -p "test_*.py" -v)
set_tests_properties("workflow: cost model fit recovers known coefficients, keeps hand-set ones"
                     PROPERTIES TIMEOUT 120)

# The Snakemake workflow end to end on config/tiny.yaml with the programs of this build, into a
# results folder inside the build tree (tests/workflow/run_tiny_workflow.sh says what it checks).
# Scheduling (CI runs `ctest -j2` on 2 cores): the workflow and cluster tests are the longest, so a
# COST (seconds on an idle 2-core machine, approximately) makes ctest start them first, and they
# are not RUN_SERIAL: the shorter tests fill the cores their job graphs leave idle (they run their
# own `snakemake -j2`; results folders and SLURM clusters of their own, so nothing is shared).
# The cluster tests run side by side: each starts its own single-node SLURM (own folder, free
# ports; local_slurm.sh), and three of them mostly wait for SLURM, so a lock between them only
# lengthened the critical path (in CI their chain was the whole suite's wall time).
find_program(SNAKEMAKE snakemake)
if(SNAKEMAKE)
  # Seconds: lint, a failing job's error line (tests/workflow/run_workflow_checks.sh).
  add_test(NAME "workflow: lint, job errors"
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/workflow/run_workflow_checks.sh ${PROJECT_SOURCE_DIR}
                   $<TARGET_FILE_DIR:edbd-init> ${CMAKE_CURRENT_BINARY_DIR}/workflow-checks)
  set_tests_properties("workflow: lint, job errors" PROPERTIES TIMEOUT 300)
  add_test(NAME "workflow: tiny config end to end (figures, key numbers, reruns)"
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/workflow/run_tiny_workflow.sh ${PROJECT_SOURCE_DIR}
                   $<TARGET_FILE_DIR:edbd-init> ${CMAKE_CURRENT_BINARY_DIR}/workflow-tiny)
  set_tests_properties("workflow: tiny config end to end (figures, key numbers, reruns)"
                       PROPERTIES TIMEOUT 2400 LABELS slow COST 200 FIXTURES_SETUP tiny_workflow)
  add_test(NAME "workflow: single figures alone from an empty results folder"
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/workflow/run_single_figures.sh ${PROJECT_SOURCE_DIR}
                   $<TARGET_FILE_DIR:edbd-init> ${CMAKE_CURRENT_BINARY_DIR}/workflow-single)
  set_tests_properties("workflow: single figures alone from an empty results folder"
                       PROPERTIES TIMEOUT 900 LABELS slow COST 60)

  # The cluster path on a real single-node SLURM that the tests start and stop themselves
  # (tests/cluster/local_slurm.sh; skipped, exit 77, where its daemons cannot start): two figures
  # of the tiny workflow and all they need (a fifth of its jobs, every kind of rule) through the
  # SLURM profile against the local run above (the fixture). The whole tiny workflow through SLURM
  # took 357 s after the fixture's 253 s: that chain was the suite's wall time (CI over 15 min).
  add_test(NAME "cluster: tiny-workflow figures through the SLURM profile equal the local run"
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cluster/run_cluster_workflow.sh ${PROJECT_SOURCE_DIR}
                   $<TARGET_FILE_DIR:edbd-init> ${CMAKE_CURRENT_BINARY_DIR}/cluster-tiny
                   ${CMAKE_CURRENT_BINARY_DIR}/workflow-tiny)
  set_tests_properties("cluster: tiny-workflow figures through the SLURM profile equal the local run"
                       PROPERTIES TIMEOUT 1800 LABELS slow COST 80 SKIP_RETURN_CODE 77 FIXTURES_REQUIRED tiny_workflow)
  # A production stopped at its wall-time limit (SIGTERM checkpoint) is resubmitted and continued
  # bitwise; Ctrl-C cancels the submitted jobs; Snakemake's native --slurm executor.
  add_test(NAME "cluster: wall-time kill is retried and continued bitwise"
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cluster/run_cluster_walltime.sh ${PROJECT_SOURCE_DIR}
                   $<TARGET_FILE_DIR:edbd-init> ${CMAKE_CURRENT_BINARY_DIR}/cluster-walltime)
  set_tests_properties("cluster: wall-time kill is retried and continued bitwise"
                       PROPERTIES TIMEOUT 1800 LABELS slow COST 100 SKIP_RETURN_CODE 77)
  add_test(NAME "cluster: Ctrl-C cancels the submitted jobs"
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cluster/run_cluster_cancel.sh ${PROJECT_SOURCE_DIR}
                   $<TARGET_FILE_DIR:edbd-init> ${CMAKE_CURRENT_BINARY_DIR}/cluster-cancel)
  set_tests_properties("cluster: Ctrl-C cancels the submitted jobs"
                       PROPERTIES TIMEOUT 900 LABELS slow COST 30 SKIP_RETURN_CODE 77)
  add_test(NAME "cluster: native --slurm executor gives the local trajectory"
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cluster/run_cluster_native.sh ${PROJECT_SOURCE_DIR}
                   $<TARGET_FILE_DIR:edbd-init> ${CMAKE_CURRENT_BINARY_DIR}/cluster-native)
  set_tests_properties("cluster: native --slurm executor gives the local trajectory"
                       PROPERTIES TIMEOUT 900 LABELS slow COST 40 SKIP_RETURN_CODE 77)
endif()
