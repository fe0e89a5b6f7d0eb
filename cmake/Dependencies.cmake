# Every dependency is a Debian 12 package (scripts/setup.sh installs them);
# configuring and building download nothing.
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Threads REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(MODBUS REQUIRED IMPORTED_TARGET libmodbus)   # ships only a .pc file
pkg_check_modules(TOMLPP REQUIRED IMPORTED_TARGET tomlplusplus)
pkg_check_modules(MOSQUITTO REQUIRED IMPORTED_TARGET libmosquitto)  # the MQTT publisher (docs/mqtt.md)
# Aravis: GenICam / GigE Vision (the GenICam scanner, its camera simulator).
# An imported target: its GLib headers are SYSTEM includes, out of -Werror.
pkg_check_modules(ARAVIS REQUIRED IMPORTED_TARGET aravis-0.8)
find_package(nlohmann_json 3.11 REQUIRED)
find_package(CLI11 2.1 REQUIRED)
# civetweb: the HMI's HTTP server (docs/decisions.md). Found by hand: Debian
# 12's civetweb-config.cmake also wants /usr/bin/civetweb (another package).
find_path(CIVETWEB_INCLUDE_DIR civetweb.h REQUIRED)
find_library(CIVETWEB_LIBRARY civetweb REQUIRED)
add_library(civetweb::civetweb UNKNOWN IMPORTED)
set_target_properties(civetweb::civetweb PROPERTIES IMPORTED_LOCATION ${CIVETWEB_LIBRARY}
  INTERFACE_INCLUDE_DIRECTORIES ${CIVETWEB_INCLUDE_DIR})
if(OVICUT_BUILD_TESTS)
  find_package(GTest REQUIRED)
endif()
if(OVICUT_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
endif()
