# Each folder below tests/ with a CMakeLists.txt is one area's tests; they are
# added here by glob so that an area is added without editing this file.
include(GoogleTest)

# ovicut_test(NAME SOURCES... [LINKS ...] [LABELS ...]): a gtest executable.
function(ovicut_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LINKS;LABELS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LINKS} GTest::gtest GTest::gtest_main ovicut_warnings ovicut_sanitize)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE
    OVICUT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    OVICUT_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "${T_LABELS}")
endfunction()

# For development builds: OVICUT_TEST_AREAS="config;support" adds only those.
set(OVICUT_TEST_AREAS "" CACHE STRING "only these test folders (empty: all)")
file(GLOB areas LIST_DIRECTORIES true CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*)
list(SORT areas)
foreach(area IN LISTS areas)
  get_filename_component(area_name ${area} NAME)
  if(area_name STREQUAL "fuzz")  # its own build (OVICUT_FUZZ, preset fuzz)
    continue()
  endif()
  if(OVICUT_TEST_AREAS AND NOT area_name IN_LIST OVICUT_TEST_AREAS)
    continue()
  endif()
  if(IS_DIRECTORY ${area} AND EXISTS ${area}/CMakeLists.txt)
    add_subdirectory(${area})
  endif()
endforeach()
