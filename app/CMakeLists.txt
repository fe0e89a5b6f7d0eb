# app/core: the cell (state machine, interlocks, alarms, journal); knows every
# layer but sim. app/cli: the subcommands, the only place besides the tests that
# links the simulator. app/main: the ovicut executable.
ovicut_layer(ovicut_app ${CMAKE_CURRENT_SOURCE_DIR}/core
  LINKS ovicut_drivers ovicut_hal ovicut_algo ovicut_config nlohmann_json::nlohmann_json Threads::Threads)

ovicut_layer(ovicut_cli ${CMAKE_CURRENT_SOURCE_DIR}/cli
  LINKS ovicut_app ovicut_sim CLI11::CLI11 nlohmann_json::nlohmann_json)

add_executable(ovicut ${CMAKE_CURRENT_SOURCE_DIR}/main/main.cpp)
target_link_libraries(ovicut PRIVATE ovicut_cli ovicut_warnings)
