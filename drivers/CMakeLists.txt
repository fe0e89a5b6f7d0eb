# Devices on top of the HAL, each a state machine stepped by the control cycle.
ovicut_layer(ovicut_drivers ${CMAKE_CURRENT_SOURCE_DIR} LINKS ovicut_hal ovicut_algo ovicut_config)
