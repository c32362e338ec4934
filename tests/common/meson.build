# Synthetic stereo footage with known geometry, shared by the core tests and
# the core demo.
synthetic_lib = static_library('synthetic-stereo',
  files('synthetic-stereo.cpp'),
  pic : true,
)
synthetic_dep = declare_dependency(
  link_with : synthetic_lib,
  include_directories : include_directories('.'),
)
