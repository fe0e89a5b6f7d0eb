# app/runtime: systemd notify and watchdog.
ovicut_test(services_sd_notify_test SOURCES sd_notify_test.cpp
  LINKS ovicut_runtime ovicut_test_support LABELS unit)
