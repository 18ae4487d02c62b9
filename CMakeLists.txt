cmake_minimum_required(VERSION 3.20)
project(edbd VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
# No -ffast-math and no -march=native: results must be bitwise reproducible across machines. No
# contraction into FMA in any build type (GCC contracts by default where a kernel's target has FMA).
set(CMAKE_CXX_FLAGS_RELEASE "-O3 -DNDEBUG -fno-math-errno")
add_compile_options(-Wall -Wextra -Wpedantic -ffp-contract=off)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)

add_subdirectory(src)
add_subdirectory(bench)

include(CTest)
if(BUILD_TESTING)
  add_subdirectory(tests)
endif()
