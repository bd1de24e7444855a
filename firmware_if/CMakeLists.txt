# firmware_if: every byte that leaves a process. Depends on Eigen and libc only.
add_library(pronk_firmware_if
  bus_budget.cpp
  bus_factory.cpp
  can_bus.cpp
  imu_protocol.cpp
  mit_protocol.cpp
  posix_wait.cpp
  socketcan_bus.cpp
  udp_frame_codec.cpp
  udp_multicast_bus.cpp)
add_library(pronk::firmware_if ALIAS pronk_firmware_if)
target_include_directories(pronk_firmware_if PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(pronk_firmware_if PUBLIC Eigen3::Eigen)
pronk_target_warnings(pronk_firmware_if)
