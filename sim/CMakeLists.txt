# sim: the hardware emulator. Uses core/model for URDF loading only (never planning or WBC).
find_package(PkgConfig REQUIRED)
pkg_check_modules(ODE REQUIRED IMPORTED_TARGET ode)

add_library(pronk_sim
  emulator.cpp
  motor_driver.cpp
  ode_world.cpp
  sim_command.cpp
  virtual_imu.cpp
  world_config.cpp)
add_library(pronk::sim ALIAS pronk_sim)
target_include_directories(pronk_sim PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(pronk_sim PUBLIC pronk::model pronk::firmware_if pronk::lcm PkgConfig::ODE PRIVATE pronk::common)
pronk_target_warnings(pronk_sim)
