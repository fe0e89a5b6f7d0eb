# The planner: point clouds (algo/cloud), cut planning (algo/plan), the scan
# and plan files (app/scanning, app/planning).
ovicut_test(plan_unit_test
  SOURCES readers_test.cpp cloud_test.cpp point_buckets_test.cpp path_fit_test.cpp end_finder_test.cpp sparse_end_test.cpp
          contour_branch_test.cpp centre_line_test.cpp transit_test.cpp
  LINKS ovicut_app
  LABELS unit)

# 50 random simulated carcasses in 5 batches, and the refusals.
ovicut_test(plan_sim_test
  SOURCES plan_sim_test.cpp
  LINKS ovicut_app ovicut_sim
  LABELS sim)

# Reachability with the shipped cell over random carcasses.
ovicut_test(plan_reach_test
  SOURCES plan_reach_test.cpp
  LINKS ovicut_app ovicut_sim
  LABELS sim)

# The RAPID module of a reach-checked plan, read back.
ovicut_test(plan_rapid_test
  SOURCES plan_rapid_test.cpp
  LINKS ovicut_app ovicut_sim
  LABELS sim)

# `ovicut plan` end to end: the program run on a simulated scan folder.
ovicut_test(plan_cli_test
  SOURCES plan_cli_test.cpp
  LINKS ovicut_app ovicut_sim nlohmann_json::nlohmann_json
  LABELS sim)
target_compile_definitions(plan_cli_test PRIVATE OVICUT_BINARY="$<TARGET_FILE:ovicut>")
add_dependencies(plan_cli_test ovicut)

# Accuracy against the spec's truth: both shape families at 0.1 and 0.3 mm
# noise, a few fixed seeds (the full run: docs/planning.md).
ovicut_test(plan_accuracy_test
  SOURCES plan_accuracy_test.cpp
  LINKS ovicut_app ovicut_sim
  LABELS sim)

# Metamorphic relations (no truth needed): moved cloud, half the points,
# reversed scan order, strays and holes away from the landmarks.
ovicut_test(plan_support_test
  SOURCES plan_support_test.cpp
  LINKS ovicut_app ovicut_sim
  LABELS sim)
ovicut_test(plan_metamorphic_test
  SOURCES plan_metamorphic_test.cpp
  LINKS ovicut_app ovicut_sim
  LABELS sim)

# The error budget through a solved calibration: one carcass per family
# planned with the true and with a solved X, Y (the full run and the
# calibration-noise sweep: docs/planning.md, "Error budget").
ovicut_test(plan_calib_budget_test
  SOURCES plan_calib_budget_test.cpp
  LINKS ovicut_app ovicut_sim
  LABELS sim)
