# Services around the cell: journal, status file, control channel,
# sd_notify, and the ctl / status commands.
ovicut_test(services_journal_test SOURCES journal_test.cpp journal_recovery_test.cpp
  LINKS ovicut_app ovicut_test_support LABELS unit)
ovicut_test(services_status_test SOURCES status_test.cpp
  LINKS ovicut_app ovicut_test_support LABELS unit)
ovicut_test(services_control_test SOURCES control_test.cpp
  LINKS ovicut_app ovicut_test_support LABELS unit)
ovicut_test(services_sd_notify_test SOURCES sd_notify_test.cpp
  LINKS ovicut_runtime LABELS unit)
ovicut_test(services_cli_test SOURCES cli_test.cpp
  LINKS ovicut_cli ovicut_app LABELS unit)
