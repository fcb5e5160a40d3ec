#include "client/web/http_server.h"

#include <malloc.h>
#include <unistd.h>

#include <fstream>
#include <sstream>

#include <fmt/format.h>
#include <httplib.h>

#include "client/web/assets.h"

namespace kvp::client::web {

namespace {

using Json = nlohmann::json;

// Content types with a charset parameter: Debian's cpp-httplib is built with brotli and
// compresses "application/json", "image/svg+xml" and "text/*" whenever the browser accepts
// "br", at a cost of about 1 s for a 2000-step plan's JSON and 5 s for its 1.3 MB SVG on this
// machine (measured; see tests/bench/README.md, "web"). It compresses only those exact types,
// so these pass uncompressed: on loopback, bytes are cheaper than the CPU.
constexpr const char* kJson = "application/json; charset=utf-8";
constexpr const char* kSvg = "image/svg+xml; charset=utf-8";
constexpr const char* kJs = "application/javascript; charset=utf-8";

void send_json(httplib::Response& res, const Json& j) {
  res.set_header("Cache-Control", "no-store");
  res.set_content(j.dump(), kJson);
}

void send_error(httplib::Response& res, int code, const std::string& message) {
  res.status = code;
  res.set_content(Json{{"error", message}}.dump(), kJson);
}

std::optional<uint32_t> revision_param(const httplib::Request& req) {
  if (!req.has_param("rev")) return std::nullopt;
  try {
    const auto v = std::stoul(req.get_param_value("rev"));
    if (v > UINT32_MAX) return std::nullopt;
    return static_cast<uint32_t>(v);
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

size_t rss_bytes() {
  std::ifstream statm("/proc/self/statm");
  size_t pages = 0, resident = 0;
  statm >> pages >> resident;
  return resident * static_cast<size_t>(sysconf(_SC_PAGESIZE));
}

// glibc's view of the heap (mallinfo2): what the process allocated and holds, against RSS.
Json heap_json() {
  const auto m = mallinfo2();
  return Json{{"in_use_bytes", m.uordblks + m.hblkhd},
              {"free_bytes", m.fordblks},
              {"mmapped_bytes", m.hblkhd},
              {"arena_bytes", m.arena}};
}

Json changes_json(const Changes& c) {
  Json list = Json::array();
  for (const auto& x : c.changes) {
    Json j = {{"kind", x.kind}};
    if (!x.id.empty()) j["id"] = x.id;
    if (x.kind == "plan") {
      j["revision"] = x.revision;
      j["hash"] = fmt::format("{:016x}", x.hash);
    }
    list.push_back(std::move(j));
  }
  return Json{{"version", c.version}, {"reset", c.reset}, {"changes", std::move(list)}};
}

}  // namespace

struct HttpServer::Impl {
  httplib::Server server;
  FleetModel* model;
  SvgCache* svgs;
  HttpOptions options;
  std::atomic<bool> stopping{false};
};

Result<std::unique_ptr<HttpServer>> HttpServer::start(HttpOptions options, FleetModel& model,
                                                      SvgCache& svgs) {
  std::unique_ptr<HttpServer> self(new HttpServer());
  self->impl_ = std::make_unique<Impl>();
  auto& im = *self->impl_;
  im.model = &model;
  im.svgs = &svgs;
  im.options = std::move(options);
  const int threads = std::max(2, im.options.threads);
  im.server.new_task_queue = [threads] { return new httplib::ThreadPool(threads); };
  // An idle keep-alive connection holds a pool thread: let it go after 2 s, not 5.
  im.server.set_keep_alive_timeout(2);
  auto& srv = im.server;
  Impl* p = &im;

  srv.Get("/", [](const httplib::Request&, httplib::Response& res) {
    res.set_content(std::string(assets::kIndexHtml), "text/html; charset=utf-8");
  });
  srv.Get("/app.js", [](const httplib::Request&, httplib::Response& res) {
    res.set_content(std::string(assets::kAppJs), kJs);
  });
  srv.Get("/app.css", [](const httplib::Request&, httplib::Response& res) {
    res.set_content(std::string(assets::kAppCss), "text/css; charset=utf-8");
  });
  srv.Get("/api/fleet", [p](const httplib::Request&, httplib::Response& res) {
    send_json(res, p->model->fleet_json());
  });
  srv.Get("/api/requests", [p](const httplib::Request&, httplib::Response& res) {
    send_json(res, p->model->requests_json());
  });
  srv.Get("/api/request", [p](const httplib::Request& req, httplib::Response& res) {
    auto j = p->model->request_json(req.get_param_value("id"));
    if (!j) return send_error(res, 404, "no such request");
    send_json(res, *j);
  });
  srv.Get("/api/plan", [p](const httplib::Request& req, httplib::Response& res) {
    auto rev = revision_param(req);
    if (!rev) return send_error(res, 400, "rev: a plan revision number");
    auto j = p->model->plan_json(req.get_param_value("id"), *rev);
    if (!j) return send_error(res, 404, "that plan revision is not held");
    send_json(res, *j);
  });
  srv.Get("/api/svg", [p](const httplib::Request& req, httplib::Response& res) {
    auto rev = revision_param(req);
    if (!rev) return send_error(res, 400, "rev: a plan revision number");
    const std::string id = req.get_param_value("id");
    if (req.get_param_value("force") != "1") {
      const auto held = p->model->held_plan(id, *rev);
      if (held.plan && held.plan->nodes.size() > p->options.svg_max_nodes) {
        res.status = 413;
        res.set_content(
            Json{{"error", fmt::format("a plan of {} nodes is not drawn (over {}); "
                                       "&force=1 draws it",
                                       held.plan->nodes.size(), p->options.svg_max_nodes)},
                 {"nodes", held.plan->nodes.size()},
                 {"svg_max_nodes", p->options.svg_max_nodes}}
                .dump(),
            kJson);
        return;
      }
    }
    auto svg = p->svgs->get(id, *rev);
    if (!svg) {
      return send_error(res, svg.error().code == ErrorCode::kInvalidArgument ? 404 : 500,
                        svg.error().message);
    }
    // The page asks for a content (&h=, the plan's hash from /api/plan or /api/request): that
    // URL always names the same picture, so the browser may keep it. Without h, or when the
    // revision has been republished with other content since, it is not to be kept.
    const std::string hash = fmt::format("{:016x}", svg->hash);
    res.set_header("Cache-Control", req.has_param("h") && req.get_param_value("h") == hash
                                        ? "private, max-age=3600"
                                        : "no-store");
    res.set_header("X-Plan-Hash", hash);
    res.set_content(*svg->text, kSvg);
  });
  srv.Get("/api/health", [p](const httplib::Request&, httplib::Response& res) {
    send_json(res, Json{{"requests", p->model->request_count()},
                        {"plans", p->model->plan_count()},
                        {"svg_bytes", p->svgs->bytes()},
                        {"svg_renders", p->svgs->renders()},
                        {"svg_max_nodes", p->options.svg_max_nodes},
                        {"rss_bytes", rss_bytes()},
                        {"heap", heap_json()},
                        {"version", p->model->version()},
                        {"cancel_allowed", static_cast<bool>(p->options.cancel)}});
  });
  srv.Get("/scene.glb", [p](const httplib::Request&, httplib::Response& res) {
    if (p->options.scene_file.empty()) return send_error(res, 404, "no scene (kvp-web --scene)");
    std::ifstream in(p->options.scene_file, std::ios::binary);
    if (!in) return send_error(res, 404, "cannot read " + p->options.scene_file);
    std::stringstream s;
    s << in.rdbuf();
    res.set_header("Cache-Control", "no-store");
    res.set_content(s.str(), "model/gltf-binary");
  });
  srv.Post("/api/cancel", [p](const httplib::Request& req, httplib::Response& res) {
    if (!p->options.cancel) {
      return send_error(res, 403, "kvp-web runs with monitor rights only (no --allow-cancel)");
    }
    const std::string id = req.get_param_value("id");
    if (id.empty()) return send_error(res, 400, "id: the request to cancel");
    if (auto ok = p->options.cancel(id, "canceled from kvp-web"); !ok) {
      return send_error(res, 502, ok.error().message);
    }
    send_json(res, Json{{"canceling", id}});
  });
  srv.Get("/api/events", [p](const httplib::Request&, httplib::Response& res) {
    res.set_header("Cache-Control", "no-store");
    auto seen = std::make_shared<uint64_t>(p->model->version());
    res.set_chunked_content_provider(
        "text/event-stream", [p, seen](size_t, httplib::DataSink& sink) {
          if (p->stopping) return false;
          // At most 2 s without a write: writing is how a closed page is noticed (the write
          // fails and the stream ends), so a gone page holds its pool thread for 2-4 s only.
          const auto c = p->model->wait_changes(*seen, std::chrono::seconds(2));
          if (p->stopping) return false;
          std::string out;
          if (c.version == *seen) {
            out = ": keep-alive\n\n";
          } else {
            out = "event: change\ndata: " + changes_json(c).dump() + "\n\n";
            *seen = c.version;
          }
          return sink.write(out.data(), out.size());
        });
  });

  const int port =
      im.options.port == 0
          ? srv.bind_to_any_port(im.options.host)
          : (srv.bind_to_port(im.options.host, im.options.port) ? im.options.port : -1);
  if (port <= 0) {
    return std::unexpected(
        Error{ErrorCode::kInvalidArgument,
              fmt::format("cannot listen on {}:{}", im.options.host, im.options.port)});
  }
  self->port_ = port;
  self->thread_ = std::thread([p] { p->server.listen_after_bind(); });
  return self;
}

HttpServer::~HttpServer() { stop(); }

void HttpServer::stop() {
  if (!impl_ || impl_->stopping.exchange(true)) return;
  impl_->model->wake_all();
  impl_->server.stop();
  if (thread_.joinable()) thread_.join();
}

}  // namespace kvp::client::web
