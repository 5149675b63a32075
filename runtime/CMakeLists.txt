# city_runtime and cityplay: placeholder until the player lands.
