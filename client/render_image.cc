#include "client/render_image.h"

#include <graphviz/cgraph.h>
#include <graphviz/gvc.h>

#include <memory>
#include <mutex>

#include <fmt/format.h>

#include "client/render.h"

namespace kvp::client {
namespace {

std::mutex& graphviz_mutex() {
  static std::mutex m;
  return m;
}

// Graphviz's messages of the current call (under graphviz_mutex), instead of its stderr.
std::string& graphviz_errors() {
  static std::string text;
  return text;
}
int collect_error(char* message) {
  graphviz_errors() += message;
  return 0;
}

// The plugin context, made once and kept for the process's life (Graphviz loads its plugins
// into it; freeing and re-making it per call costs a few milliseconds).
GVC_t* context() {
  static GVC_t* gvc = [] {
    agseterrf(collect_error);
    agseterr(AGERR);  // warnings are not errors
    return gvContext();
  }();
  return gvc;
}

struct GraphCloser {
  void operator()(Agraph_t* g) const { agclose(g); }
};

}  // namespace

std::optional<ImageFormat> image_format(const std::string& name) {
  if (name == "svg") return ImageFormat::kSvg;
  if (name == "png") return ImageFormat::kPng;
  return std::nullopt;
}

Result<std::string> render_image(const msg::Plan& plan, const msg::ExecutionStatus* status,
                                 ImageFormat format) {
  const std::string dot = render_dot(plan, status);
  std::lock_guard lock(graphviz_mutex());
  GVC_t* gvc = context();
  graphviz_errors().clear();
  if (gvc == nullptr) return fail(ErrorCode::kTool, "Graphviz's context could not be made");
  std::unique_ptr<Agraph_t, GraphCloser> graph(agmemread(dot.c_str()));
  if (!graph) {
    return fail(ErrorCode::kTool,
                fmt::format("Graphviz could not read the plan's graph: {}", graphviz_errors()));
  }
  if (gvLayout(gvc, graph.get(), "dot") != 0) {
    return fail(ErrorCode::kTool,
                fmt::format("Graphviz's dot layout failed: {}{}", graphviz_errors(),
                            graphviz_errors().empty() ? "(is Debian's libgvc6 with its plugins "
                                                        "installed?)"
                                                      : ""));
  }
  char* data = nullptr;
  unsigned int length = 0;
  const char* renderer = format == ImageFormat::kSvg ? "svg" : "png";
  const int rc = gvRenderData(gvc, graph.get(), renderer, &data, &length);
  std::string out;
  if (rc == 0 && data != nullptr) out.assign(data, length);
  if (data != nullptr) gvFreeRenderData(data);
  gvFreeLayout(gvc, graph.get());
  if (rc != 0 || out.empty()) {
    return fail(ErrorCode::kTool,
                fmt::format("Graphviz could not render {}: {}", renderer,
                            graphviz_errors().empty() ? "no renderer plugin" : graphviz_errors()));
  }
  return out;
}

}  // namespace kvp::client
