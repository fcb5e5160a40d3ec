# kvp-web (client/README.md, "kvp-web"): a monitor-only DDS participant, an HTTP server
# (Debian's libcpp-httplib-dev, a compiled library with pkg-config) and one embedded page.
# Sees idl/ and the client library only (layering), never server/, knowledge/ or geometry/.
find_package(PkgConfig REQUIRED)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)

# The page's files become string constants at build time (embed_assets.cmake), so the binary
# serves them from anywhere and nothing is fetched.
set(web_assets
  ${CMAKE_CURRENT_SOURCE_DIR}/assets/index.html
  ${CMAKE_CURRENT_SOURCE_DIR}/assets/app.js
  ${CMAKE_CURRENT_SOURCE_DIR}/assets/app.css)
add_custom_command(
  OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/assets.cc
  COMMAND ${CMAKE_COMMAND} -DOUT=${CMAKE_CURRENT_BINARY_DIR}/assets.cc
          -DDIR=${CMAKE_CURRENT_SOURCE_DIR}/assets -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_assets.cmake
  DEPENDS ${web_assets} ${CMAKE_CURRENT_SOURCE_DIR}/embed_assets.cmake
  COMMENT "Embedding kvp-web's page")

# The model, the SVG cache and the HTTP side: what the tests drive without DDS.
add_library(kvp_web STATIC
  fleet_model.cc
  plan_hash.cc
  progress.cc
  svg_cache.cc
  svg_ids.cc
  dds_monitor.cc
  http_server.cc
  ${CMAKE_CURRENT_BINARY_DIR}/assets.cc)
target_include_directories(kvp_web PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(kvp_web PUBLIC kvp_client kvp_client_graphviz PRIVATE PkgConfig::HTTPLIB)
kvp_warnings(kvp_web)

add_executable(kvp-web main.cc)
target_link_libraries(kvp-web PRIVATE kvp_web kvp_client CLI11::CLI11 kvp_version)
kvp_warnings(kvp-web)
