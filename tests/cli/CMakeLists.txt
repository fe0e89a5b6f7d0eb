# app/cli: the ctl and status commands.
ovicut_test(services_cli_test SOURCES cli_test.cpp
  LINKS ovicut_cli ovicut_app ovicut_test_support LABELS unit)
