# `ovicut run` end to end on the real transports against a simulated plant on loopback.
# The broker case uses tests/mqtt's rig (Debian's mosquitto on 127.0.0.1); a
# build that leaves that area out (OVICUT_TEST_AREAS) gets it added here.
if(NOT TARGET ovicut_mqtt_rig)
  add_subdirectory(${PROJECT_SOURCE_DIR}/tests/mqtt ${CMAKE_CURRENT_BINARY_DIR}/mqtt)
endif()
ovicut_test(run_e2e_test SOURCES run_e2e_test.cpp run_plant.cpp LINKS ovicut_app_sim ovicut_mqtt_rig LABELS sim)
target_compile_definitions(run_e2e_test PRIVATE OVICUT_BINARY="$<TARGET_FILE:ovicut>")
add_dependencies(run_e2e_test ovicut)
# The same with transport = "genicam" against the GigE Vision camera simulator
# on 127.0.0.1 (GVCP port 3956: the lock gvcp_127_0_0_1, tests/genicam_scanner).
# It runs alone (RUN_SERIAL): the controller, the plant and a camera that
# renders every frame need the runner's two cores, and beside another heavy
# case in the sanitizer build it lost the valve terminal (a CI run).
add_executable(run_e2e_genicam_test run_e2e_genicam_test.cpp run_plant.cpp)
target_link_libraries(run_e2e_genicam_test PRIVATE ovicut_app_sim GTest::gtest GTest::gtest_main ovicut_warnings
  ovicut_sanitize)
target_include_directories(run_e2e_genicam_test PRIVATE ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(run_e2e_genicam_test PRIVATE OVICUT_BINARY="$<TARGET_FILE:ovicut>"
  OVICUT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(run_e2e_genicam_test ovicut)
gtest_discover_tests(run_e2e_genicam_test DISCOVERY_TIMEOUT 60
  PROPERTIES LABELS sim RESOURCE_LOCK gvcp_127_0_0_1 RUN_SERIAL TRUE TIMEOUT 300)
