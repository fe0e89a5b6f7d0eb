# Calibration: solvers, simulator, files, command.
# The generator's sources are compiled in (it needs only ovicut_algo), so the
# solver tests do not depend on the rest of the simulator library.
set(calib_sim_sources ${PROJECT_SOURCE_DIR}/sim/calib/calib_samples.cpp ${PROJECT_SOURCE_DIR}/sim/calib/sample_file_writer.cpp)
ovicut_test(calib_solver_test
  SOURCES residual_model_test.cpp whitening_test.cpp normal_inverse_test.cpp robust_test.cpp paper_test.cpp sim_test.cpp alloc_test.cpp ml_parity_test.cpp noise_estimate_test.cpp
    ml_reference.cpp ${calib_sim_sources}
  LINKS ovicut_algo ovicut_test_support
  LABELS unit)
target_compile_definitions(calib_solver_test PRIVATE EIGEN_RUNTIME_NO_MALLOC)

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/files_test.cpp)
ovicut_test(calib_files_test
  SOURCES files_test.cpp cli_test.cpp real_data_test.cpp cross_validation_test.cpp plain_lsq.cpp
  LINKS ovicut_cli ovicut_app ovicut_sim
  LABELS unit)
endif()

if(OVICUT_BUILD_BENCHMARKS AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench_calib.cpp)
  add_executable(calib_bench bench_calib.cpp ml_reference.cpp ${calib_sim_sources})
  target_link_libraries(calib_bench PRIVATE ovicut_algo benchmark::benchmark ovicut_warnings)
  target_include_directories(calib_bench PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_definitions(calib_bench PRIVATE OVICUT_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared")
endif()
