# app/status: the snapshot, its JSON, the status file writer and reader.
ovicut_test(services_status_test SOURCES status_test.cpp
  LINKS ovicut_app ovicut_test_support LABELS unit)
