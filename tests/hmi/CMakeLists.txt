# The HMI (app/hmi, docs/hmi.md): its parts, a load test against a simulated
# cell in real time, the API over HTTP and the page in headless chromium.
ovicut_test(hmi_unit_test SOURCES hmi_unit_test.cpp LINKS ovicut_hmi LABELS unit)
ovicut_test(hmi_load_test SOURCES hmi_load_test.cpp LINKS ovicut_app_sim ovicut_hmi ovicut_test_support LABELS sim)

# Debian's python3 (the one python3-selenium is installed for), not one
# that happens to come first on PATH.
find_program(OVICUT_DEBIAN_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH REQUIRED)
add_test(NAME hmi_api_test
  COMMAND ${OVICUT_DEBIAN_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/hmi_api_test.py $<TARGET_FILE:ovicut> ${PROJECT_SOURCE_DIR})
add_test(NAME hmi_browser_test
  COMMAND ${OVICUT_DEBIAN_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/hmi_browser_test.py $<TARGET_FILE:ovicut>
          ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR}/hmi-screenshot.png)
set_tests_properties(hmi_api_test hmi_browser_test PROPERTIES TIMEOUT 90 LABELS sim)
