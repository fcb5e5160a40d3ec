# kvp_util: small helpers shared by several layers without joining them (no DDS, no knowledge,
# no geometry): strict YAML reading for the configuration, scenario and robot-model files.
find_package(yaml-cpp REQUIRED)

add_library(kvp_util STATIC strict_yaml.cc)
target_link_libraries(kvp_util PUBLIC yaml-cpp PRIVATE fmt::fmt)
kvp_expose_headers(kvp_util util)
kvp_warnings(kvp_util)
