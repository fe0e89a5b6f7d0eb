# app/control: the ovicut ctl socket, server and client.
ovicut_test(services_control_test SOURCES control_test.cpp
  LINKS ovicut_app ovicut_test_support LABELS unit)
