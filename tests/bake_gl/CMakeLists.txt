# Bake-side features checked through the GL column renderer (needs city_runtime, i.e. CITY_BUILD_PLAYER).
city_add_test(bake_gl_test SOURCES hidden_walls_gl_test.cpp LIBS city_bake city_runtime LABELS gl)
