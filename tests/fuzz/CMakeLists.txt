# libFuzzer targets, one per parser (tests/fuzz/README.md). Configured only
# with OVICUT_FUZZ=ON (preset `fuzz`, clang-14): the top-level file then adds
# this folder alone, and it compiles only the sources the parsers need.
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "OVICUT_FUZZ needs clang (libFuzzer): use the `fuzz` preset")
endif()

# Instrumented code: the library sources get coverage and sanitizers, the
# targets link libFuzzer's main as well.
add_library(fuzz_instrument INTERFACE)
target_compile_options(fuzz_instrument INTERFACE
  -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
target_link_options(fuzz_instrument INTERFACE -fsanitize=address,undefined)
target_include_directories(fuzz_instrument INTERFACE ${PROJECT_SOURCE_DIR})
# cmake/Warnings.cmake's set, but clang's -Wconversion includes
# -Wsign-conversion and gcc's (C++) does not: the code is held to gcc's set.
add_library(fuzz_warnings INTERFACE)
target_compile_options(fuzz_warnings INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion -Werror)

# fuzz_lib(NAME SOURCES... LINKS ...): the project's sources one group of targets needs.
function(fuzz_lib name)
  cmake_parse_arguments(L "" "" "SOURCES;LINKS" ${ARGN})
  list(TRANSFORM L_SOURCES PREPEND ${PROJECT_SOURCE_DIR}/)
  add_library(${name} STATIC ${L_SOURCES})
  target_link_libraries(${name} PUBLIC fuzz_instrument Eigen3::Eigen ${L_LINKS} PRIVATE fuzz_warnings)
endfunction()

configure_file(${PROJECT_SOURCE_DIR}/config/embedded_sim_config.cpp.in
  ${CMAKE_CURRENT_BINARY_DIR}/embedded_sim_config.cpp @ONLY)

fuzz_lib(fuzz_lib_scan SOURCES app/scanning/ply_parse.cpp app/scanning/xyz_parse.cpp)
fuzz_lib(fuzz_lib_calib SOURCES app/calibration/sample_file.cpp app/calibration/calib_json.cpp app/support/json_syntax.cpp
  app/support/atomic_file.cpp algo/calib/so3.cpp LINKS nlohmann_json::nlohmann_json)
fuzz_lib(fuzz_lib_config SOURCES config/loader.cpp config/toml_section.cpp config/load_calibration.cpp
  config/load_cell.cpp config/load_hmi.cpp config/load_mqtt.cpp config/load_process.cpp config/load_robots.cpp config/load_valve_terminal.cpp
  LINKS PkgConfig::TOMLPP)
target_sources(fuzz_lib_config PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/embedded_sim_config.cpp)
fuzz_lib(fuzz_lib_journal SOURCES app/journal/journal_format.cpp app/journal/journal_reader.cpp
  app/journal/journal_record.cpp)
fuzz_lib(fuzz_lib_scanner SOURCES drivers/scanner_link/scanner_wire.cpp)
fuzz_lib(fuzz_lib_modbus SOURCES hal/clock.cpp hal/linux/libmodbus_master.cpp
  drivers/valve_terminal/valve_terminal.cpp drivers/driver_error.cpp LINKS PkgConfig::MODBUS Threads::Threads)
fuzz_lib(fuzz_lib_can SOURCES drivers/robot_link/crc.cpp drivers/robot_link/protocol.cpp
  drivers/robot_link/wire_pose.cpp hal/linux/udp_can_bus.cpp)

# One target per parser; scripts/test-fuzz.sh runs each on tests/fuzz/corpus/<name>/.
set(OVICUT_FUZZ_TARGETS "")
function(fuzz_target name lib)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE ${lib} fuzz_warnings)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  set(OVICUT_FUZZ_TARGETS ${OVICUT_FUZZ_TARGETS} ${name} PARENT_SCOPE)
endfunction()
fuzz_target(fuzz_ply fuzz_lib_scan)
fuzz_target(fuzz_xyz fuzz_lib_scan)
fuzz_target(fuzz_samples fuzz_lib_calib)
fuzz_target(fuzz_calib_json fuzz_lib_calib)
fuzz_target(fuzz_config_toml fuzz_lib_config)
fuzz_target(fuzz_journal fuzz_lib_journal)
fuzz_target(fuzz_scanner_link fuzz_lib_scanner)
fuzz_target(fuzz_modbus_response fuzz_lib_modbus)
fuzz_target(fuzz_can_frame fuzz_lib_can)
fuzz_target(fuzz_udp_datagram fuzz_lib_can)
add_custom_target(fuzz_all DEPENDS ${OVICUT_FUZZ_TARGETS})
