# Virtual buses and device models. Linked only into ovicut's sim commands and the tests.
ovicut_layer(ovicut_sim ${CMAKE_CURRENT_SOURCE_DIR} LINKS ovicut_drivers ovicut_hal ovicut_algo ovicut_config PkgConfig::MODBUS Threads::Threads)
