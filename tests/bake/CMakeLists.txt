city_add_test(rasterizer_test SOURCES grid_rasterizer_test.cpp LIBS city_bake)
# bake_test needs the wall extractor: enabled below once it exists
