# The GigE Vision camera simulator read by Aravis's own tools (arv-tool-0.8,
# Debian aravis-tools-cli). GVCP's port 3956 on 127.0.0.1 is one per host:
# every test that runs a camera simulator takes the lock gvcp_127_0_0_1.
add_test(NAME genicam_camera_arv_tool COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/arv_tool_check.sh $<TARGET_FILE:ovicut>)
set_tests_properties(genicam_camera_arv_tool PROPERTIES LABELS sim SKIP_RETURN_CODE 77 TIMEOUT 60
  RESOURCE_LOCK gvcp_127_0_0_1)
