# kvp_client: the client library and the `kvp` command line. Sees idl/ only (plus fmt, spdlog,
# CLI11, nlohmann-json).
find_package(nlohmann_json REQUIRED)
find_package(CLI11 REQUIRED)

add_library(kvp_client STATIC
  client.cc
  error.cc
  monitor_view.cc
  render_dot.cc
  render_json.cc
  render_svg.cc
  render_text.cc
  request.cc)
target_link_libraries(kvp_client PUBLIC kvp_idl kvp_plan_schema nlohmann_json::nlohmann_json fmt::fmt spdlog::spdlog)
kvp_expose_headers(kvp_client client)
kvp_warnings(kvp_client)

# The command line: commands in a library so tests can also drive them in-process.
add_library(kvp_cli STATIC
  cli/app.cc
  cli/commands.cc
  cli/common.cc
  cli/interrupt.cc)
target_link_libraries(kvp_cli PUBLIC kvp_client CLI11::CLI11 PRIVATE kvp_version)
kvp_warnings(kvp_cli)

add_executable(kvp cli/main.cc)
target_link_libraries(kvp PRIVATE kvp_cli)
kvp_warnings(kvp)

add_subdirectory(web)
