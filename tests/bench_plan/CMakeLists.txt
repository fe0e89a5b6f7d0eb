# The plan benchmark (docs/benchmarks.md "cut plan"). Not
# registered with ctest: scripts/bench-plan.sh generates the dense scan
# folders and runs it, with hyperfine on `ovicut plan` and /usr/bin/time for
# the peak memory of each carcass. Excluded from the default build (the
# script builds the targets by name), so a normal build never compiles PCL.
if(OVICUT_BUILD_BENCHMARKS)
  # Dense simulated scan folders (exactly N points per scan) and calib.json.
  add_executable(bench_plan_gen EXCLUDE_FROM_ALL gen_scans.cpp)
  target_link_libraries(bench_plan_gen PRIVATE ovicut_app ovicut_sim ovicut_warnings)
  target_include_directories(bench_plan_gen PRIVATE ${PROJECT_SOURCE_DIR})

  add_executable(bench_plan EXCLUDE_FROM_ALL bench_plan.cpp)
  target_link_libraries(bench_plan PRIVATE ovicut_app ovicut_warnings Threads::Threads)
  target_include_directories(bench_plan PRIVATE ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR})

  # PCL is a benchmark-only comparison (Debian libpcl-dev); the build never needs it.
  find_package(PCL 1.13 QUIET COMPONENTS common io filters)
  if(PCL_FOUND)
    add_library(bench_plan_pcl STATIC EXCLUDE_FROM_ALL pcl_pipeline.cpp)
    # PCL's headers as system headers: our warnings stay errors for our code.
    target_include_directories(bench_plan_pcl SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
    target_compile_definitions(bench_plan_pcl PRIVATE ${PCL_DEFINITIONS})
    target_link_libraries(bench_plan_pcl PRIVATE ${PCL_LIBRARIES} Eigen3::Eigen ovicut_warnings)
    target_link_libraries(bench_plan PRIVATE bench_plan_pcl)
    target_compile_definitions(bench_plan PRIVATE OVICUT_BENCH_HAVE_PCL=1)
  else()
    message(STATUS "bench_plan: PCL 1.13 (common io filters) not found: the PCL comparison is not built")
  endif()
endif()
