ovicut_test(config_test SOURCES config_load_test.cpp config_refusal_test.cpp LINKS ovicut_config LABELS unit)
