# Debian's urdfdom and its dependencies, never the copies that pip packages (Pinocchio's, a test
# dependency, under cmeel.prefix) bring along: found here first, their configs are the ones used.
find_package(console_bridge REQUIRED NO_CMAKE_PATH NO_CMAKE_ENVIRONMENT_PATH)
find_package(urdfdom_headers REQUIRED NO_CMAKE_PATH NO_CMAKE_ENVIRONMENT_PATH)
find_package(urdfdom REQUIRED NO_CMAKE_PATH NO_CMAKE_ENVIRONMENT_PATH)
# Collision meshes (STL, COLLADA, OBJ) for their bounding boxes: Debian's assimp, likewise.
find_package(assimp REQUIRED NO_CMAKE_PATH NO_CMAKE_ENVIRONMENT_PATH)
find_package(yaml-cpp REQUIRED)

# core/common: the input-error type, strict YAML reading, a JSON writer.
add_library(pronk_common common/config_reader.cpp)
add_library(pronk::common ALIAS pronk_common)
target_include_directories(pronk_common PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(pronk_common PUBLIC Eigen3::Eigen yaml-cpp)
pronk_target_warnings(pronk_common)

# core/model: URDF + robot config -> floating-base model, kinematics and dynamics.
add_library(pronk_model
  model/algorithms.cpp
  model/configuration.cpp
  model/leg_geometry.cpp
  model/mesh_bounds.cpp
  model/model.cpp
  model/robot_config.cpp
  model/urdf_loader.cpp
  model/urdf_numbers.cpp)
add_library(pronk::model ALIAS pronk_model)
target_include_directories(pronk_model PUBLIC ${PROJECT_SOURCE_DIR})
target_include_directories(pronk_model SYSTEM PRIVATE ${urdfdom_INCLUDE_DIRS})
target_link_libraries(pronk_model PUBLIC Eigen3::Eigen PRIVATE pronk::common pronk::firmware_if ${urdfdom_LIBRARIES} tinyxml assimp::assimp)
pronk_target_warnings(pronk_model)

# core/wbc: whole-body control by hierarchical optimization (QPs on eiquadprog).
find_package(eiquadprog CONFIG REQUIRED)
add_library(pronk_wbc wbc/hierarchical_qp.cpp wbc/tasks.cpp wbc/whole_body_controller.cpp)
add_library(pronk::wbc ALIAS pronk_wbc)
target_include_directories(pronk_wbc PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(pronk_wbc PUBLIC pronk::model Eigen3::Eigen PRIVATE eiquadprog::eiquadprog)
pronk_target_warnings(pronk_wbc)

# core/planning: gaits, contact schedules, support polygons, CoM motion (SQP on eiquadprog, SLSQP on
# NLopt), footholds, swing and leg inverse kinematics, the planner thread.
find_package(NLopt CONFIG REQUIRED)
find_package(Threads REQUIRED)
add_library(pronk_planning
  planning/chain_qp.cpp
  planning/com_motion.cpp
  planning/com_spline.cpp
  planning/foothold_qp.cpp
  planning/gait.cpp
  planning/leg_ik.cpp
  planning/planner.cpp
  planning/planner_thread.cpp
  planning/plan_tracker.cpp
  planning/plan_telemetry.cpp
  planning/support_polygon.cpp
  planning/swing.cpp
  planning/terrain.cpp
  planning/turning.cpp)
add_library(pronk::planning ALIAS pronk_planning)
target_include_directories(pronk_planning PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(pronk_planning PUBLIC pronk::model pronk::wbc pronk::lcm Eigen3::Eigen PRIVATE pronk::common eiquadprog::eiquadprog ${NLOPT_LIBRARIES} Threads::Threads)
pronk_target_warnings(pronk_planning)

# core/estimation: the base state estimator (IMU + leg kinematics Kalman filter).
add_library(pronk_estimation estimation/contact_detector.cpp estimation/slip_detector.cpp estimation/state_estimator.cpp)
add_library(pronk::estimation ALIAS pronk_estimation)
target_include_directories(pronk_estimation PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(pronk_estimation PUBLIC pronk::model Eigen3::Eigen)
pronk_target_warnings(pronk_estimation)

# core/runtime: robot I/O over CAN, the controller's period (with the planner thread), safety, operator commands, telemetry.
add_library(pronk_runtime
  runtime/bus_load.cpp
  runtime/controller.cpp
  runtime/driver_monitor.cpp
  runtime/locomotion.cpp
  runtime/loop_runner.cpp
  runtime/modes.cpp
  runtime/operator_command.cpp
  runtime/robot_io.cpp
  runtime/rt_check.cpp
  runtime/safety.cpp
  runtime/safety_supervisor.cpp
  runtime/telemetry.cpp)
add_library(pronk::runtime ALIAS pronk_runtime)
target_include_directories(pronk_runtime PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(pronk_runtime PUBLIC pronk::lcm pronk::estimation pronk::wbc pronk::planning pronk::model pronk::firmware_if
                                     Threads::Threads)
pronk_target_warnings(pronk_runtime)

# core/bringup: commissioning a robot on its buses (scan against the config's motor map, readings
# against the joint limits, zero offsets from a calibration posture written into the config, one
# guarded joint move at a time against the IMU).
add_library(pronk_bringup bringup/calibrate.cpp bringup/check.cpp bringup/config_edit.cpp bringup/directions.cpp
                          bringup/jog.cpp bringup/scan.cpp bringup/session.cpp)
add_library(pronk::bringup ALIAS pronk_bringup)
target_include_directories(pronk_bringup PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(pronk_bringup PUBLIC pronk::model pronk::firmware_if)
pronk_target_warnings(pronk_bringup)
