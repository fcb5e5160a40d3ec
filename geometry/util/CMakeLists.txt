# kvp_util: strict YAML reading for the configuration, scenario and robot-model files, shared by
# geometry/motion (robot-model sidecars), server/ (server.yaml) and drivers/ (scenarios). It
# lives under geometry/ because every layer that reads YAML may use geometry; it uses neither
# geometry nor knowledge nor DDS itself (tests/layering checks the last two).
find_package(yaml-cpp REQUIRED)

add_library(kvp_util STATIC strict_yaml.cc)
target_link_libraries(kvp_util PUBLIC yaml-cpp PRIVATE fmt::fmt)
kvp_expose_headers(kvp_util geometry)
kvp_warnings(kvp_util)
