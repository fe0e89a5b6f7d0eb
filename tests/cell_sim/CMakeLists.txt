# Hardware-in-the-loop tests of the whole cell on virtual buses.
ovicut_test(cell_sim_cycle_test SOURCES full_cycle_test.cpp cycle_timing_test.cpp sterilise_interrupted_test.cpp LINKS ovicut_app_sim LABELS sim)
ovicut_test(cell_sim_fault_test SOURCES fault_matrix_test.cpp LINKS ovicut_app_sim LABELS sim)
ovicut_test(cell_sim_alloc_test SOURCES cycle_alloc_test.cpp LINKS ovicut_app_sim ovicut_test_support LABELS sim)
ovicut_test(cell_sim_recovery_test SOURCES crash_recovery_test.cpp LINKS ovicut_app_sim LABELS sim)
target_compile_definitions(cell_sim_recovery_test PRIVATE OVICUT_BINARY="$<TARGET_FILE:ovicut>")
add_dependencies(cell_sim_recovery_test ovicut)

if(OVICUT_BUILD_BENCHMARKS)
  # Not registered with ctest: run by hand, results in docs/benchmarks.md ("cell").
  add_executable(cell_bench cell_bench.cpp)
  target_link_libraries(cell_bench PRIVATE ovicut_cli ovicut_warnings)
  target_include_directories(cell_bench PRIVATE ${PROJECT_SOURCE_DIR})
endif()
