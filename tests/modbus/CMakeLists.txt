# Modbus layer: the libmodbus master against the valve-terminal simulator
# (a real TCP server on 127.0.0.1), the valve terminal, clamp bank and safety
# input drivers, the mbpoll script, and the round-trip benchmark.
set(MODBUS_LIBS ovicut_sim ovicut_drivers ovicut_hal ovicut_config)

ovicut_test(modbus_master_test SOURCES master_server_test.cpp LINKS ${MODBUS_LIBS} LABELS sim)
ovicut_test(modbus_valve_terminal_test SOURCES valve_terminal_test.cpp LINKS ${MODBUS_LIBS} LABELS sim)
ovicut_test(modbus_clamp_bank_test SOURCES clamp_bank_test.cpp clamp_bank_unit_test.cpp clamp_bank_config_test.cpp LINKS ${MODBUS_LIBS} LABELS sim)
ovicut_test(modbus_safety_test SOURCES safety_inputs_test.cpp table_plan_test.cpp LINKS ${MODBUS_LIBS} LABELS unit)
ovicut_test(modbus_alloc_test SOURCES alloc_test.cpp LINKS ${MODBUS_LIBS} ovicut_test_support LABELS sim)

# A test-only main for the script while app/cli/cli.cpp does not dispatch yet;
# the script prefers the real `ovicut` binary when it serves the command.
# It compiles the command's own source, so it does not wait on the rest of ovicut_cli.
add_executable(ovicut_sim_vt_testmain sim_vt_testmain.cpp ${PROJECT_SOURCE_DIR}/app/cli/cmd_sim_valve_terminal.cpp)
target_link_libraries(ovicut_sim_vt_testmain PRIVATE ovicut_sim ovicut_config ovicut_warnings ovicut_sanitize)
target_include_directories(ovicut_sim_vt_testmain PRIVATE ${PROJECT_SOURCE_DIR})
find_program(MBPOLL mbpoll)
add_test(NAME modbus_mbpoll_script
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/sim_valve_terminal_mbpoll.sh
          $<TARGET_FILE:ovicut> $<TARGET_FILE:ovicut_sim_vt_testmain>)
set_tests_properties(modbus_mbpoll_script PROPERTIES LABELS script TIMEOUT 60 SKIP_RETURN_CODE 77)

if(OVICUT_BUILD_BENCHMARKS)
  add_executable(bench_modbus bench_modbus.cpp)
  target_link_libraries(bench_modbus PRIVATE ${MODBUS_LIBS} ovicut_test_support benchmark::benchmark ovicut_warnings)
endif()
