# The code follows .clang-format (scripts/check_format.sh).
add_test(NAME format_check COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/check_format.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(format_check PROPERTIES LABELS "unit")

# The check must be able to fail: a fixture with a badly formatted source.
add_test(NAME format_check_catches_violation
  COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/check_format.sh ${CMAKE_CURRENT_SOURCE_DIR}/fixture_unformatted)
set_tests_properties(format_check_catches_violation PROPERTIES LABELS "unit" WILL_FAIL TRUE)
