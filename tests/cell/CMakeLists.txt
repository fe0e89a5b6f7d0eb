ovicut_test(cell_logic_test SOURCES packml_test.cpp interlocks_test.cpp clamp_fault_alarm_test.cpp LINKS ovicut_app LABELS unit)
