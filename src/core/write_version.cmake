# Writes OUT from IN (src/core/version.hpp.in) with the program version: git describe of
# SOURCE_DIR, or FALLBACK (the project version) outside a git checkout. Run at every build (the
# edbd_version target of src/CMakeLists.txt), so a rebuild after a commit or an edit records the new version; OUT is
# only touched when the version changed, so an unchanged version recompiles nothing.
execute_process(COMMAND git describe --tags --always --dirty
                WORKING_DIRECTORY ${SOURCE_DIR}
                OUTPUT_VARIABLE EDBD_GIT_DESCRIBE OUTPUT_STRIP_TRAILING_WHITESPACE
                ERROR_QUIET)
if(NOT EDBD_GIT_DESCRIBE)
  set(EDBD_GIT_DESCRIBE "${FALLBACK}")
endif()
configure_file(${IN} ${OUT}.new @ONLY)
execute_process(COMMAND ${CMAKE_COMMAND} -E copy_if_different ${OUT}.new ${OUT})
file(REMOVE ${OUT}.new)
