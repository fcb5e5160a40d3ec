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
  render_text.cc
  request.cc)
target_link_libraries(kvp_client PUBLIC kvp_idl kvp_plan_schema nlohmann_json::nlohmann_json fmt::fmt spdlog::spdlog)
kvp_expose_headers(kvp_client client)
kvp_warnings(kvp_client)

# Plan pictures through Graphviz's library (render_image.h), apart so that programs drawing
# none (agents, embedders) do not link Graphviz. Debian: libgraphviz-dev.
find_package(PkgConfig REQUIRED)
pkg_check_modules(GVC REQUIRED IMPORTED_TARGET libgvc)
add_library(kvp_client_graphviz STATIC render_image.cc)
target_link_libraries(kvp_client_graphviz PUBLIC kvp_client PRIVATE PkgConfig::GVC)
kvp_warnings(kvp_client_graphviz)

# The command line: commands in a library so tests can also drive them in-process.
add_library(kvp_cli STATIC
  cli/app.cc
  cli/commands.cc
  cli/common.cc
  cli/interrupt.cc)
target_link_libraries(kvp_cli PUBLIC kvp_client kvp_client_graphviz CLI11::CLI11 PRIVATE kvp_version)
kvp_warnings(kvp_cli)

add_executable(kvp cli/main.cc)
target_link_libraries(kvp PRIVATE kvp_cli)
kvp_warnings(kvp)

add_subdirectory(web)
