# app/core: the cell (state machine, interlocks, alarms, journal); knows every
# layer but sim. app/cli: the subcommands, the only place besides the tests that
# links the simulator. app/main: the ovicut executable.
ovicut_layer(ovicut_app ${CMAKE_CURRENT_SOURCE_DIR}/core
  LINKS ovicut_drivers ovicut_hal ovicut_algo ovicut_config nlohmann_json::nlohmann_json Threads::Threads)

# app/hmi: the operator's web page (docs/hmi.md), its assets compiled in.
ovicut_layer(ovicut_hmi ${CMAKE_CURRENT_SOURCE_DIR}/hmi
  LINKS ovicut_app civetweb::civetweb nlohmann_json::nlohmann_json Threads::Threads)
file(GLOB OVICUT_HMI_ASSETS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/hmi/assets/*)
add_custom_command(OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/hmi_assets.cpp
  COMMAND ${CMAKE_COMMAND} -DOUT=${CMAKE_CURRENT_BINARY_DIR}/hmi_assets.cpp
          -DDIR=${CMAKE_CURRENT_SOURCE_DIR}/hmi/assets -P ${CMAKE_CURRENT_SOURCE_DIR}/hmi/embed_assets.cmake
  DEPENDS ${OVICUT_HMI_ASSETS} ${CMAKE_CURRENT_SOURCE_DIR}/hmi/embed_assets.cmake
  COMMENT "Embedding the HMI's page")
target_sources(ovicut_hmi PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/hmi_assets.cpp)

ovicut_layer(ovicut_cli ${CMAKE_CURRENT_SOURCE_DIR}/cli
  LINKS ovicut_app ovicut_hmi ovicut_sim CLI11::CLI11 nlohmann_json::nlohmann_json)

add_executable(ovicut ${CMAKE_CURRENT_SOURCE_DIR}/main/main.cpp)
target_link_libraries(ovicut PRIVATE ovicut_cli ovicut_warnings)
