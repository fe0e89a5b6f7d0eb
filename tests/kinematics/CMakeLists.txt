ovicut_test(kinematics_test
  SOURCES opw_forward_test.cpp opw_inverse_test.cpp opw_select_test.cpp opw_misc_test.cpp
          opw_alloc_test.cpp
  LINKS ovicut_algo ovicut_test_support
  LABELS unit)

if(OVICUT_BUILD_BENCHMARKS)
  # Not registered with ctest: run by hand, results in docs/bench-kinematics.md.
  add_executable(kinematics_bench kinematics_bench.cpp)
  target_link_libraries(kinematics_bench PRIVATE ovicut_algo benchmark::benchmark ovicut_warnings)
  target_include_directories(kinematics_bench PRIVATE ${PROJECT_SOURCE_DIR})
endif()
