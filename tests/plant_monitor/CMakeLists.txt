# The plant monitor (sim/plant_monitor): every rule broken on purpose must be caught.
ovicut_test(plant_monitor_mutation_test SOURCES mutation_test.cpp LINKS ovicut_app_sim LABELS sim)
ovicut_test(plant_monitor_test SOURCES plant_monitor_test.cpp LINKS ovicut_sim LABELS sim)
