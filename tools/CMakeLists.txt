find_package(CLI11 REQUIRED)

add_executable(pronk-model pronk_model_main.cpp)
target_link_libraries(pronk-model PRIVATE pronk::model CLI11::CLI11)
pronk_target_warnings(pronk-model)
