# Robot link, CAN HAL, virtual/UDP buses, robot simulator (docs/robot-link.md).
set(RL_LINKS ovicut_sim ovicut_drivers ovicut_hal ovicut_algo ovicut_config)

ovicut_test(robot_link_codec_test SOURCES codec_test.cpp fuzz_test.cpp golden_frames_test.cpp LINKS ${RL_LINKS} LABELS unit)
ovicut_test(socketcan_error_test SOURCES socketcan_error_test.cpp LINKS ovicut_hal LABELS unit)
ovicut_test(virtual_can_bus_test SOURCES virtual_can_bus_test.cpp LINKS ${RL_LINKS} ovicut_test_support LABELS unit)
ovicut_test(robot_link_sim_test SOURCES robot_link_sim_test.cpp robot_link_faults_test.cpp robot_motion_profile_test.cpp LINKS ${RL_LINKS} LABELS sim)
ovicut_test(robot_link_lifecycle_test SOURCES robot_link_lifecycle_test.cpp LINKS ${RL_LINKS} LABELS unit)
ovicut_test(robot_link_alloc_test SOURCES robot_link_alloc_test.cpp LINKS ${RL_LINKS} ovicut_test_support LABELS sim)

# The programs the qemu guest runs (a busybox initramfs, no shared libraries)
# are linked statically. ovicut_hal and ovicut_sim pull in libmodbus, which
# Debian ships only as a shared library, so these link their CAN sources
# directly: the SocketCAN and UDP buses, the robot link, the robot simulator,
# and the pure ovicut_algo (kinematics). Nothing here needs libmodbus.
add_library(ovicut_can_standalone STATIC
  ${PROJECT_SOURCE_DIR}/hal/clock.cpp
  ${PROJECT_SOURCE_DIR}/hal/linux/socketcan_bus.cpp
  ${PROJECT_SOURCE_DIR}/hal/linux/socketcan_error.cpp
  ${PROJECT_SOURCE_DIR}/drivers/robot_link/crc.cpp
  ${PROJECT_SOURCE_DIR}/drivers/robot_link/protocol.cpp
  ${PROJECT_SOURCE_DIR}/drivers/robot_link/wire_pose.cpp
  ${PROJECT_SOURCE_DIR}/drivers/robot_link/robot_link.cpp
  ${PROJECT_SOURCE_DIR}/drivers/driver_error.cpp
  ${PROJECT_SOURCE_DIR}/hal/linux/udp_can_bus.cpp
  ${PROJECT_SOURCE_DIR}/sim/can/virtual_can_bus.cpp
  ${PROJECT_SOURCE_DIR}/sim/robot/robot_simulator.cpp
  ${PROJECT_SOURCE_DIR}/sim/robot/robot_motion.cpp
  ${PROJECT_SOURCE_DIR}/sim/robot/robot_path_reception.cpp
  scenario.cpp)
target_include_directories(ovicut_can_standalone PUBLIC ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(ovicut_can_standalone PUBLIC ovicut_algo ovicut_sanitize PRIVATE ovicut_warnings)

# Real SocketCAN: skips here (no vcan), runs in the qemu guest (tests/kernel).
ovicut_test(socketcan_test SOURCES socketcan_test.cpp LINKS ovicut_can_standalone LABELS unit)

# The two-process programs: robot simulator and controller, over --can IFACE
# or --udp LOCAL REMOTE (docs/robot-link.md "Two-process tests and the qemu guest").
add_executable(robot_link_vcan_robot robot_program.cpp)
target_link_libraries(robot_link_vcan_robot PRIVATE ovicut_can_standalone ovicut_warnings)
add_executable(robot_link_vcan_controller controller_program.cpp)
target_link_libraries(robot_link_vcan_controller PRIVATE ovicut_can_standalone ovicut_warnings)
if(NOT OVICUT_SANITIZE)  # the sanitizer runtime cannot be linked statically
  foreach(t socketcan_test robot_link_vcan_robot robot_link_vcan_controller)
    target_link_options(${t} PRIVATE -static)
  endforeach()
endif()

ovicut_test(robot_link_udp_test SOURCES robot_link_udp_test.cpp scenario.cpp LINKS ${RL_LINKS} LABELS sim)
target_compile_definitions(robot_link_udp_test PRIVATE OVICUT_ROBOT_PROGRAM="$<TARGET_FILE:robot_link_vcan_robot>")
add_dependencies(robot_link_udp_test robot_link_vcan_robot)

if(OVICUT_BUILD_BENCHMARKS)
  add_executable(bench_can bench_can.cpp)
  target_link_libraries(bench_can PRIVATE ${RL_LINKS} ovicut_test_support benchmark::benchmark ovicut_warnings)
  target_include_directories(bench_can PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR})
endif()
