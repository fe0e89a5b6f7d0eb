# Plant data over MQTT (app/mqtt, docs/mqtt.md). The broker tests start
# Debian's mosquitto on 127.0.0.1 (scripts/setup.sh test); in CI (env CI) a
# missing mosquitto fails them.
add_library(ovicut_mqtt_rig STATIC broker_rig.cpp)
target_link_libraries(ovicut_mqtt_rig PUBLIC ovicut_config PkgConfig::MOSQUITTO nlohmann_json::nlohmann_json
  PRIVATE ovicut_warnings)
target_include_directories(ovicut_mqtt_rig PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR})

ovicut_test(mqtt_unit_test SOURCES outbox_test.cpp mqtt_config_test.cpp record_tap_test.cpp LINKS ovicut_mqtt ovicut_mqtt_rig LABELS unit)
ovicut_test(mqtt_timing_test SOURCES cycle_timing_test.cpp LINKS ovicut_app_sim ovicut_mqtt_rig LABELS sim)
ovicut_test(mqtt_broker_test SOURCES sim_on_broker_test.cpp LINKS ovicut_mqtt_rig ovicut_test_support LABELS sim)
target_compile_definitions(mqtt_broker_test PRIVATE OVICUT_BINARY="$<TARGET_FILE:ovicut>")
add_dependencies(mqtt_broker_test ovicut)
ovicut_test(mqtt_alloc_test SOURCES cycle_alloc_mqtt_test.cpp LINKS ovicut_app_sim ovicut_mqtt_rig ovicut_test_support
  LABELS sim)
ovicut_test(mqtt_tls_test SOURCES tls_on_broker_test.cpp LINKS ovicut_mqtt_rig LABELS sim)
target_compile_definitions(mqtt_tls_test PRIVATE OVICUT_BINARY="$<TARGET_FILE:ovicut>")
add_dependencies(mqtt_tls_test ovicut)
