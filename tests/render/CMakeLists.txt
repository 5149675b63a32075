# The reference renderer and the image comparison, tested on their own (no column renderer needed).
city_add_test(reference_test SOURCES reference_test.cpp test_scenes.cpp LIBS city_runtime city_bake LABELS gl)

# The column renderer against the reference. Needs the column renderer and the wall extractor.
city_add_test(render_test SOURCES render_test.cpp test_scenes.cpp LIBS city_runtime city_bake LABELS gl)

# The column renderer against the reference on baked scenes with terrain (both draw the height field).
city_add_test(terrain_render_test SOURCES terrain_render_test.cpp test_scenes.cpp LIBS city_runtime city_bake LABELS gl)

# Roofs (format v3) against a rasterization of the original mesh, gables and floors included.
city_add_test(roof_render_test SOURCES roof_render_test.cpp LIBS city_runtime city_bake city_scenegen LABELS gl)
