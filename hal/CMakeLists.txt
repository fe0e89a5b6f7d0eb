# Interfaces to the world and their Linux implementations. Knows nothing of
# drivers, app or sim.
ovicut_layer(ovicut_hal ${CMAKE_CURRENT_SOURCE_DIR} LINKS ovicut_algo PkgConfig::MODBUS PkgConfig::ARAVIS Threads::Threads)
