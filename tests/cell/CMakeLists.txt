ovicut_test(cell_logic_test SOURCES packml_test.cpp LINKS ovicut_app LABELS unit)
