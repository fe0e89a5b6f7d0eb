# The cell's calibration mode on the simulated cell: C1, the sequence,
# the solve and calib.json, refusals, and no allocation in the cycle.
ovicut_test(cell_calib_mode_test SOURCES calib_mode_test.cpp LINKS ovicut_app_sim LABELS sim)
ovicut_test(cell_calib_rollback_test SOURCES calib_rollback_test.cpp LINKS ovicut_app_sim LABELS sim)
ovicut_test(cell_calib_poses_test SOURCES calib_poses_test.cpp LINKS ovicut_app_sim LABELS unit)
ovicut_test(cell_calib_alloc_test SOURCES calib_alloc_test.cpp LINKS ovicut_app_sim ovicut_test_support LABELS sim)

# `ovicut sim --calibrate --carcasses 1`: calibration mode, then production with its result.
add_test(NAME cell_calib_sim_cli
  COMMAND $<TARGET_FILE:ovicut> sim --calibrate --carcasses 1 --out ${CMAKE_CURRENT_BINARY_DIR}/sim-calibrate-out
          --report ${CMAKE_CURRENT_BINARY_DIR}/sim-calibrate-out/report.json)
set_tests_properties(cell_calib_sim_cli PROPERTIES LABELS sim TIMEOUT 600)

# Designs the calibration poses of config/cell.sim.toml (by hand, not a test).
add_executable(cell_calib_pose_design calib_pose_design.cpp)
target_link_libraries(cell_calib_pose_design PRIVATE ovicut_algo ovicut_warnings ovicut_sanitize)
target_include_directories(cell_calib_pose_design PRIVATE ${PROJECT_SOURCE_DIR})
