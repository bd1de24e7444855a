find_package(CLI11 REQUIRED)

add_executable(pronk-model pronk_model_main.cpp)
target_link_libraries(pronk-model PRIVATE pronk::model pronk::runtime CLI11::CLI11)
pronk_target_warnings(pronk-model)

add_executable(pronk-dbc pronk_dbc_main.cpp)
target_link_libraries(pronk-dbc PRIVATE pronk::model pronk::firmware_if CLI11::CLI11)
pronk_target_warnings(pronk-dbc)

add_executable(pronk-emulator pronk_emulator_main.cpp)
target_link_libraries(pronk-emulator PRIVATE pronk::sim pronk::model CLI11::CLI11)
pronk_target_warnings(pronk-emulator)

add_executable(pronk-plan pronk_plan_main.cpp)
target_link_libraries(pronk-plan PRIVATE pronk::planning pronk::lcm CLI11::CLI11)
pronk_target_warnings(pronk-plan)

add_executable(pronk-controller pronk_controller_main.cpp)
target_link_libraries(pronk-controller PRIVATE pronk::runtime pronk::planning CLI11::CLI11)
pronk_target_warnings(pronk-controller)

add_executable(pronkctl pronkctl_main.cpp)
target_link_libraries(pronkctl PRIVATE pronk::runtime CLI11::CLI11)
pronk_target_warnings(pronkctl)
