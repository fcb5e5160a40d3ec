#pragma once
// The page's files, embedded in the binary at build time from client/web/assets/ (see
// client/web/CMakeLists.txt), so kvp-web serves them from anywhere and downloads nothing.

#include <string_view>

namespace kvp::client::web::assets {

extern const std::string_view kIndexHtml;
extern const std::string_view kAppJs;
extern const std::string_view kAppCss;

}  // namespace kvp::client::web::assets
