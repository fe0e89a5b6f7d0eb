# The HMI (app/hmi, docs/hmi.md): its parts, a load test against a simulated
# cell in real time, the API over HTTP and the page in headless chromium.
ovicut_test(hmi_unit_test SOURCES hmi_unit_test.cpp LINKS ovicut_hmi LABELS unit)
ovicut_test(hmi_load_test SOURCES hmi_load_test.cpp LINKS ovicut_app_sim ovicut_hmi ovicut_test_support LABELS sim)

find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME hmi_api_test
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/hmi_api_test.py $<TARGET_FILE:ovicut> ${PROJECT_SOURCE_DIR})
add_test(NAME hmi_browser_test
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/hmi_browser_test.py $<TARGET_FILE:ovicut>
          ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR}/hmi-screenshot.png)
set_tests_properties(hmi_api_test hmi_browser_test PROPERTIES TIMEOUT 90 LABELS sim)
