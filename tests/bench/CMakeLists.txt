# citybench: camera paths, and a tiny end-to-end run (report columns, fragments per pixel).
city_add_test(bench_test SOURCES bench_test.cpp LIBS city_bench city_scenegen LABELS gl)
