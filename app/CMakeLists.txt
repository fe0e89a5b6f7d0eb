# app/ is cut by feature (docs/architecture.md, one README per folder).
# ovicut_app: the controller's features, no simulator, no web server;
# ovicut_hmi: the operator's web page (civetweb, assets compiled in);
# ovicut_runtime: the real cell's cycle (uses both); ovicut_app_sim: the
# simulated cell (app/simulation), the only feature that links sim/;
# ovicut_cli: the subcommands; ovicut: main().
set(OVICUT_APP_FEATURES cell safety calibration planning scanning journal status control support)
set(app_dirs)
foreach(f IN LISTS OVICUT_APP_FEATURES)
  list(APPEND app_dirs ${CMAKE_CURRENT_SOURCE_DIR}/${f})
endforeach()
ovicut_layer(ovicut_app "${app_dirs}"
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

# app/mqtt: plant data to the line's broker (docs/mqtt.md), libmosquitto.
ovicut_layer(ovicut_mqtt ${CMAKE_CURRENT_SOURCE_DIR}/mqtt
  LINKS ovicut_app PkgConfig::MOSQUITTO nlohmann_json::nlohmann_json Threads::Threads)

ovicut_layer(ovicut_runtime ${CMAKE_CURRENT_SOURCE_DIR}/runtime LINKS ovicut_app ovicut_hmi ovicut_mqtt)

ovicut_layer(ovicut_app_sim ${CMAKE_CURRENT_SOURCE_DIR}/simulation
  LINKS ovicut_app ovicut_hmi ovicut_runtime ovicut_mqtt ovicut_sim nlohmann_json::nlohmann_json)

ovicut_layer(ovicut_cli ${CMAKE_CURRENT_SOURCE_DIR}/cli
  LINKS ovicut_app ovicut_hmi ovicut_runtime ovicut_app_sim CLI11::CLI11 nlohmann_json::nlohmann_json)

add_executable(ovicut ${CMAKE_CURRENT_SOURCE_DIR}/main/main.cpp)
target_link_libraries(ovicut PRIVATE ovicut_cli ovicut_warnings)
