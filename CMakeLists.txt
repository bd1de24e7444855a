cmake_minimum_required(VERSION 3.25)
project(pronk VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(PRONK_WERROR "Treat compiler warnings as errors (on in CI)" OFF)
set(PRONK_PYTHON "python3" CACHE FILEPATH "Python for tools and tests (tools/pronk sets the venv's)")
option(PRONK_BUILD_TESTS "Build tests and benchmarks" ON)
option(PRONK_FUZZ "Build only firmware_if and its libFuzzer targets (clang; the fuzz preset)" OFF)

include(cmake/PronkWarnings.cmake)

# Dependencies, each found where it is used: see the CMakeLists.txt of each folder.
find_package(Eigen3 3.4 REQUIRED NO_MODULE)

include(CTest)

add_subdirectory(firmware_if)
if(PRONK_FUZZ)
  # The fuzz build instruments the decoders with the sanitizers; firmware_if alone suffices.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined)
  add_subdirectory(test/fuzz)
  return()
endif()
add_subdirectory(core)
add_subdirectory(sim)
add_subdirectory(tools)
if(PRONK_BUILD_TESTS AND BUILD_TESTING)
  add_subdirectory(test)
endif()
