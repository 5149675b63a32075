# citybake: the command-line baker (options, batch, report) over city_bake.
