#pragma once
// Pictures of a plan tree: render_dot's graph (client/render.h) laid out and drawn by Graphviz's
// library (libgvc/libcgraph, Debian's libgraphviz-dev), in-process: no `dot` program needed.
// Its own library (kvp_client_graphviz) so that programs that draw no pictures do not link
// Graphviz.
//
// Thread safety: Graphviz keeps global state (its error handler, the plugin context), so calls
// are serialized on one process-wide mutex; any thread may call.

#include <optional>
#include <string>

#include "client/error.h"
#include "idl/msg/types.h"

namespace kvp::client {

enum class ImageFormat { kSvg, kPng };

/// "svg", "png"; nullopt for anything else.
std::optional<ImageFormat> image_format(const std::string& name);

/// The plan drawn as an image (SVG text or PNG bytes), `status`'s execution marked as in
/// render_dot. kTool with Graphviz's own message when the layout or the renderer fails (e.g. a
/// missing plugin: Debian's libgvc6 ships them).
Result<std::string> render_image(const msg::Plan& plan, const msg::ExecutionStatus* status,
                                 ImageFormat format);

/// render_image as SVG.
inline Result<std::string> render_svg(const msg::Plan& plan,
                                      const msg::ExecutionStatus* status = nullptr) {
  return render_image(plan, status, ImageFormat::kSvg);
}

}  // namespace kvp::client
