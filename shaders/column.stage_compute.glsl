// Compiled first into the compute pipeline's shader: marks the stage for the shared files.
#define CITY_COMPUTE 1
