# Real SocketCAN tests: programs run inside a stock Debian kernel under qemu,
# where CAN_RAW and vcan exist (scripts/kernel/run_guest_tests.sh,
# docs/kernel-tests.md). Release builds only: sanitizer binaries need a
# runtime and shadow memory the tiny guest is not set up for, and the
# sanitized CI build excludes the label `kernel` anyway.
if(OVICUT_SANITIZE)
  return()
endif()

# The harness's own proof: plain CAN_RAW on vcan0, nothing of ovicut. Static,
# so that it runs in the guest with no library at all.
add_executable(vcan_smoke vcan_smoke.cpp)
target_link_libraries(vcan_smoke PRIVATE ovicut_warnings)
target_link_options(vcan_smoke PRIVATE -static)

# Exit codes of the harness itself without booting: skip (77) when qemu or the
# kernel package is missing, failure on a missing program. Fast, no qemu run.
add_test(NAME kernel_harness_selftest
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/harness_selftest.sh
          ${PROJECT_SOURCE_DIR}/scripts/kernel/run_guest_tests.sh
          ${CMAKE_CURRENT_BINARY_DIR}/selftest)
set_tests_properties(kernel_harness_selftest PROPERTIES LABELS script TIMEOUT 60)

# The guest test list is assembled at the end of the top-level directory, when
# every area's targets exist (tests/robot_link sorts after tests/kernel).
function(ovicut_register_kernel_tests src bin)
  set(run ${PROJECT_SOURCE_DIR}/scripts/kernel/run_guest_tests.sh)
  set(programs $<TARGET_FILE:vcan_smoke>)
  set(extra)
  set(missing)
  # The SocketCAN driver's gtest: skips on a host without vcan, really runs here.
  if(TARGET socketcan_test)
    list(APPEND programs $<TARGET_FILE:socketcan_test>)
  else()
    list(APPEND missing socketcan_test)
  endif()
  # The robot link over vcan0, robot simulator and controller as two processes.
  if(TARGET robot_link_vcan_robot AND TARGET robot_link_vcan_controller)
    list(APPEND extra --file $<TARGET_FILE:robot_link_vcan_robot>
                      --file $<TARGET_FILE:robot_link_vcan_controller>)
    list(APPEND programs ${src}/robot_link_vcan.sh)
  else()
    list(APPEND missing robot_link_vcan_robot_and_controller)
  endif()
  # A missing program fails the test (the harness refuses a path that is not
  # an executable) rather than letting it pass on what is left.
  foreach(m IN LISTS missing)
    message(WARNING "kernel_can: target ${m} does not exist; kernel_can will fail")
    list(APPEND programs ${bin}/missing-target-${m})
  endforeach()
  add_test(NAME kernel_can
    COMMAND bash ${run} --work ${bin}/guest --test-timeout 90 --boot-timeout 270
            ${extra} ${programs})
  set_tests_properties(kernel_can PROPERTIES
    LABELS kernel TIMEOUT 300 SKIP_RETURN_CODE 77 RUN_SERIAL TRUE)
endfunction()
cmake_language(EVAL CODE "
  cmake_language(DEFER DIRECTORY [[${PROJECT_SOURCE_DIR}]]
    CALL ovicut_register_kernel_tests [[${CMAKE_CURRENT_SOURCE_DIR}]] [[${CMAKE_CURRENT_BINARY_DIR}]])")
