# The carcass and scanner models of the simulator (sim/carcass, sim/scanner).
ovicut_test(sim_carcass_test
  SOURCES carcass_shape_test.cpp carcass_model_test.cpp scanner_model_test.cpp
          scan_folder_test.cpp scan_pose_design_test.cpp
  LINKS ovicut_sim
  LABELS sim)

# The 25 scans over random carcasses: coverage and the truth on the visible surface.
ovicut_test(sim_scan_set_test
  SOURCES scan_set_test.cpp
  LINKS ovicut_sim
  LABELS sim)

if(OVICUT_BUILD_BENCHMARKS)
  add_executable(bench_carcass bench_carcass.cpp)
  target_link_libraries(bench_carcass PRIVATE ovicut_sim benchmark::benchmark ovicut_warnings)
  target_include_directories(bench_carcass PRIVATE ${PROJECT_SOURCE_DIR})
endif()
