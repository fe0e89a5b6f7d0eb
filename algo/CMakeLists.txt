# Pure computation: no I/O, no bus, no clock. Links nothing of ours.
ovicut_layer(ovicut_algo ${CMAKE_CURRENT_SOURCE_DIR} LINKS Eigen3::Eigen)
