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
