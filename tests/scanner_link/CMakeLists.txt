# Scanner link: drivers::ScannerLink against the scanner-bridge simulator (a real
# TCP server on 127.0.0.1, ephemeral ports).
set(SCANNER_LINK_LIBS ovicut_sim ovicut_drivers ovicut_hal ovicut_algo)

# The allocation counter lives in tests/support; a build that leaves that area
# out (OVICUT_TEST_AREAS) gets it added here.
if(OVICUT_TEST_AREAS AND NOT "support" IN_LIST OVICUT_TEST_AREAS AND NOT TARGET ovicut_test_support)
  add_subdirectory(${PROJECT_SOURCE_DIR}/tests/support ${CMAKE_CURRENT_BINARY_DIR}/support)
endif()

ovicut_test(scanner_link_test SOURCES tcp_scanner_test.cpp LINKS ${SCANNER_LINK_LIBS} LABELS unit)
ovicut_test(scanner_link_alloc_test SOURCES tcp_scanner_alloc_test.cpp LINKS ${SCANNER_LINK_LIBS} ovicut_test_support
  LABELS unit)
