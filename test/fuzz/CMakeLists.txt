# libFuzzer targets for every decoder (clang only: the `fuzz` preset). ctest runs each briefly
# (label fuzz); a long run: build/fuzz/test/fuzz/fuzz_mit_protocol -max_total_time=3600 corpus/
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "PRONK_FUZZ needs clang (cmake --preset fuzz)")
endif()
set(PRONK_FUZZ_SECONDS 10 CACHE STRING "Seconds each fuzz target runs under ctest")
foreach(target fuzz_mit_protocol fuzz_imu_protocol fuzz_udp_frame_codec)
  add_executable(${target} ${target}.cpp)
  target_compile_options(${target} PRIVATE -fsanitize=fuzzer,address,undefined -g)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_libraries(${target} PRIVATE pronk::firmware_if)
  pronk_target_warnings(${target})
  add_test(NAME ${target} COMMAND ${target} -max_total_time=${PRONK_FUZZ_SECONDS} -rss_limit_mb=2048
           -print_final_stats=1)
  set_tests_properties(${target} PROPERTIES LABELS fuzz TIMEOUT 300)
endforeach()
