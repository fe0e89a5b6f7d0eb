# app/ is cut by feature (docs/architecture.md, one README per folder).
# ovicut_app: the controller's features, no simulator; ovicut_app_sim: the
# simulated cell (app/simulation), the only feature that links sim/;
# ovicut_cli: the subcommands; ovicut: main().
set(OVICUT_APP_FEATURES cell safety calibration planning scanning journal status control runtime support)
set(app_dirs)
foreach(f IN LISTS OVICUT_APP_FEATURES)
  list(APPEND app_dirs ${CMAKE_CURRENT_SOURCE_DIR}/${f})
endforeach()
ovicut_layer(ovicut_app "${app_dirs}"
  LINKS ovicut_drivers ovicut_hal ovicut_algo ovicut_config nlohmann_json::nlohmann_json Threads::Threads)

ovicut_layer(ovicut_app_sim ${CMAKE_CURRENT_SOURCE_DIR}/simulation
  LINKS ovicut_app ovicut_sim nlohmann_json::nlohmann_json)

ovicut_layer(ovicut_cli ${CMAKE_CURRENT_SOURCE_DIR}/cli
  LINKS ovicut_app ovicut_app_sim CLI11::CLI11 nlohmann_json::nlohmann_json)

add_executable(ovicut ${CMAKE_CURRENT_SOURCE_DIR}/main/main.cpp)
target_link_libraries(ovicut PRIVATE ovicut_cli ovicut_warnings)
