# The GenICam scanner: the Coord3D conversion (algo/scan3d), and the driver
# against the GigE Vision camera simulator on 127.0.0.1 (Aravis).
ovicut_test(coord3d_frame_test SOURCES coord3d_frame_test.cpp LINKS ovicut_algo LABELS unit)
# On 127.0.0.1's GVCP port 3956, one camera simulator per host: the tests
# take the lock gvcp_127_0_0_1 (with tests/genicam_camera and run_e2e's).
add_executable(genicam_loopback_test genicam_loopback_test.cpp)
target_link_libraries(genicam_loopback_test PRIVATE ovicut_sim ovicut_drivers GTest::gtest GTest::gtest_main
  ovicut_warnings ovicut_sanitize)
target_include_directories(genicam_loopback_test PRIVATE ${PROJECT_SOURCE_DIR})
gtest_discover_tests(genicam_loopback_test DISCOVERY_TIMEOUT 60
  PROPERTIES LABELS sim RESOURCE_LOCK gvcp_127_0_0_1 TIMEOUT 60)
ovicut_test(genicam_config_test SOURCES genicam_config_test.cpp LINKS ovicut_drivers ovicut_config LABELS unit)

# The allocation counter lives in tests/support; a build that leaves that area
# out (OVICUT_TEST_AREAS) gets it added here.
if(OVICUT_TEST_AREAS AND NOT "support" IN_LIST OVICUT_TEST_AREAS AND NOT TARGET ovicut_test_support)
  add_subdirectory(${PROJECT_SOURCE_DIR}/tests/support ${CMAKE_CURRENT_BINARY_DIR}/support)
endif()
add_executable(genicam_alloc_test genicam_alloc_test.cpp)
target_link_libraries(genicam_alloc_test PRIVATE ovicut_sim ovicut_drivers ovicut_test_support GTest::gtest
  GTest::gtest_main ovicut_warnings ovicut_sanitize)
target_include_directories(genicam_alloc_test PRIVATE ${PROJECT_SOURCE_DIR})
gtest_discover_tests(genicam_alloc_test DISCOVERY_TIMEOUT 60
  PROPERTIES LABELS sim RESOURCE_LOCK gvcp_127_0_0_1 TIMEOUT 60)
ovicut_test(genicam_status_test SOURCES genicam_status_test.cpp LINKS ovicut_app LABELS unit)
ovicut_test(genicam_scanner_test SOURCES genicam_scanner_test.cpp LINKS ovicut_drivers LABELS unit)
