# Shared test utilities: the malloc-level allocation counter, temporary folders.
add_library(ovicut_test_support STATIC alloc_counter.cpp)
target_include_directories(ovicut_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR})
target_link_libraries(ovicut_test_support PRIVATE ovicut_warnings PUBLIC ovicut_sanitize)
ovicut_test(support_test SOURCES alloc_counter_test.cpp LINKS ovicut_test_support LABELS unit)
