#pragma once
// kvp-web's HTTP side (cpp-httplib): the page, a small JSON API over a FleetModel and a
// Server-Sent-Events stream of its changes. Bound to 127.0.0.1 unless told otherwise.
//
//   GET /                      the page (assets embedded in the binary: assets.h)
//   GET /app.js, /app.css
//   GET /api/fleet             FleetModel::fleet_json()
//   GET /api/requests          FleetModel::requests_json()
//   GET /api/request?id=ID     FleetModel::request_json(), 404 when unknown
//   GET /api/plan?id=ID&rev=N  FleetModel::plan_json(), 404 when not held
//   GET /api/svg?id=ID&rev=N[&h=HASH]  the revision's current SVG (svg_cache.h), 404 / 500
//                              (Graphviz); cacheable only when h is its plan's hash (X-Plan-Hash);
//                              413 above svg_max_nodes unless &force=1
//   GET /api/events            SSE: "event: change" with {version, reset, changes: [...]}
//                              (a plan change carries its hash: a new picture to fetch),
//                              a ": keep-alive" comment after 2 s without changes
//   GET /api/health            counters: requests, plans, SVG cache bytes, process RSS, heap
//                              (glibc mallinfo2: bytes in use, free in the arenas, mmapped)
//   GET /scene.glb             the glTF given with --scene (404 without)
//   POST /api/cancel?id=ID     only with a canceler (kvp-web --allow-cancel); 403 otherwise
//
// Threads: cpp-httplib's pool of `threads` (each open event stream holds one). Ownership: the
// model and the cache must outlive the server. Thread safety: start/stop from one thread.

#include <atomic>
#include <functional>
#include <memory>
#include <string>
#include <thread>

#include "client/error.h"
#include "client/web/fleet_model.h"
#include "client/web/svg_cache.h"

namespace kvp::client::web {

struct HttpOptions {
  std::string host = "127.0.0.1";
  int port = 8080;         // 0: any free port (port() tells which)
  int threads = 32;        // each open event stream holds one
  std::string scene_file;  // a .glb to serve at /scene.glb; empty: none
  /// Plans of more nodes are not drawn unless asked with &force=1 (413 otherwise): Graphviz
  /// takes tens of seconds on them and the browser freezes seconds parsing and laying out the
  /// picture (tests/bench/README.md, "web"); the page says so and links the forced SVG.
  size_t svg_max_nodes = 3000;
  /// Cancels a request (id, reason); empty: cancelling is refused (monitor rights only).
  std::function<Result<void>(const std::string&, const std::string&)> cancel;
};

class HttpServer {
 public:
  /// Binds the port; kInvalidArgument when it cannot.
  static Result<std::unique_ptr<HttpServer>> start(HttpOptions options, FleetModel& model,
                                                   SvgCache& svgs);
  HttpServer(const HttpServer&) = delete;
  HttpServer& operator=(const HttpServer&) = delete;
  ~HttpServer();

  int port() const { return port_; }
  /// Ends open event streams and stops listening. Idempotent.
  void stop();

 private:
  struct Impl;
  HttpServer() = default;
  std::unique_ptr<Impl> impl_;
  std::thread thread_;
  int port_ = 0;
};

}  // namespace kvp::client::web
