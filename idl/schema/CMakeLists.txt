# kvp_plan_schema: the one JSON form of a plan (kvp-plan-1.schema.json) and its C++ writer and
# reader. Uses the wire's value types and names (kvp_idl) but no DDS call, so the client, the
# server tools and tests share it; knowledge/ does not (it knows no idl/): the server tools
# convert its plan trees to msg::Plan first.
find_package(nlohmann_json REQUIRED)
add_library(kvp_plan_schema STATIC plan_json.cc)
target_link_libraries(kvp_plan_schema PUBLIC kvp_idl nlohmann_json::nlohmann_json fmt::fmt)
kvp_expose_headers(kvp_plan_schema idl)
kvp_warnings(kvp_plan_schema)
set(KVP_PLAN_SCHEMA_FILE ${CMAKE_CURRENT_SOURCE_DIR}/kvp-plan-1.schema.json
  CACHE INTERNAL "the plan schema file, for tests")
