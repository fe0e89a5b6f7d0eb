# app/journal: records, the text form, the fsyncing writer, crash recovery.
ovicut_test(services_journal_test SOURCES journal_test.cpp journal_recovery_test.cpp journal_observer_test.cpp
  LINKS ovicut_app ovicut_test_support LABELS unit)
