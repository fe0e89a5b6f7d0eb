# The layering of docs/architecture.md, checked on the source tree.
add_test(NAME layers_check COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/check_layers.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(layers_check PROPERTIES LABELS "unit")

# The check must be able to fail: a fixture where algo includes a driver header.
add_test(NAME layers_check_catches_violation
  COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/check_layers.sh ${CMAKE_CURRENT_SOURCE_DIR}/fixture_violation)
set_tests_properties(layers_check_catches_violation PROPERTIES LABELS "unit" WILL_FAIL TRUE)

# ... and where a command of the real cell (cmd_run) includes a simulator header.
add_test(NAME layers_check_catches_run_using_sim
  COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/check_layers.sh ${CMAKE_CURRENT_SOURCE_DIR}/fixture_run_uses_sim)
set_tests_properties(layers_check_catches_run_using_sim PROPERTIES LABELS "unit" WILL_FAIL TRUE)

# ... and where a feature of the controller (app/cell) includes a simulator header.
add_test(NAME layers_check_catches_feature_using_sim
  COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/check_layers.sh ${CMAKE_CURRENT_SOURCE_DIR}/fixture_feature_uses_sim)
set_tests_properties(layers_check_catches_feature_using_sim PROPERTIES LABELS "unit" WILL_FAIL TRUE)
