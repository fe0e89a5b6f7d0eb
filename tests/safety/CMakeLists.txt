# app/safety: the interlock table (I1-I9, C1) and the one clamp-fault-to-alarm map.
ovicut_test(safety_logic_test SOURCES interlocks_test.cpp clamp_fault_alarm_test.cpp alarm_list_test.cpp LINKS ovicut_app LABELS unit)
