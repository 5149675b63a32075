city_add_test(rasterizer_test SOURCES grid_rasterizer_test.cpp LIBS city_bake)
city_add_test(bake_test SOURCES bake_test.cpp LIBS city_bake city_scenegen)
