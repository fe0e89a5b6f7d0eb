# The cell configuration: schema, loader, and the shipped files.
# Knows only algo's value types.
set(OVICUT_SIM_TOML ${CMAKE_CURRENT_SOURCE_DIR}/cell.sim.toml)
file(READ ${OVICUT_SIM_TOML} OVICUT_EMBEDDED_SIM_TOML)
configure_file(embedded_sim_config.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/embedded_sim_config.cpp @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${OVICUT_SIM_TOML})
ovicut_layer(ovicut_config ${CMAKE_CURRENT_SOURCE_DIR} LINKS ovicut_algo PkgConfig::TOMLPP)
target_sources(ovicut_config PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/embedded_sim_config.cpp)
