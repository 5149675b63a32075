city_add_test(readers_test SOURCES readers_test.cpp LIBS city_bake city_scenegen)
