# `ovicut run` end to end on the real transports against a simulated plant on loopback.
ovicut_test(run_e2e_test SOURCES run_e2e_test.cpp run_plant.cpp LINKS ovicut_app_sim LABELS sim)
target_compile_definitions(run_e2e_test PRIVATE OVICUT_BINARY="$<TARGET_FILE:ovicut>")
add_dependencies(run_e2e_test ovicut)
