# The planner: point clouds (algo/cloud), cut planning (algo/plan), the scan
# and plan files (app/core/scan_files, plan_files).
ovicut_test(plan_unit_test
  SOURCES readers_test.cpp cloud_test.cpp
  LINKS ovicut_app
  LABELS unit)

# 50 random simulated carcasses in 5 batches, and the refusals.
ovicut_test(plan_sim_test
  SOURCES plan_sim_test.cpp
  LINKS ovicut_app ovicut_sim
  LABELS sim)
