# The scan pose design (sim/scan_design, `ovicut design-scan`).
ovicut_test(scan_design_test
  SOURCES set_cover_test.cpp candidate_poses_test.cpp
  LINKS ovicut_sim
  LABELS unit)

# The designed poses (config/cell.designed.toml) over envelope carcasses,
# planned by the real planner; and short pose sets that must fail.
ovicut_test(scan_coverage_test
  SOURCES scan_coverage_test.cpp
  LINKS ovicut_app ovicut_sim
  LABELS sim)

# `ovicut design-scan` end to end: bad options, a small design written and loaded.
ovicut_test(design_scan_cli_test
  SOURCES design_scan_cli_test.cpp
  LINKS ovicut_app ovicut_sim
  LABELS sim)
target_compile_definitions(design_scan_cli_test PRIVATE OVICUT_BINARY="$<TARGET_FILE:ovicut>")
add_dependencies(design_scan_cli_test ovicut)
