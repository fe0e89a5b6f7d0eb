# The GenICam scanner: the Coord3D conversion (algo/scan3d), and the driver
# against the GigE Vision camera simulator on 127.0.0.1 (Aravis).
ovicut_test(coord3d_frame_test SOURCES coord3d_frame_test.cpp LINKS ovicut_algo LABELS unit)
