#pragma once
// The page of `rsms view` (tools/view/web/: index.html, view.js, view.css), compiled into the program at build
// time (embed_web_assets.cmake writes the table into the build tree), so that `rsms view` serves its own page
// wherever it is installed. `rsms view --web-dir DIR` serves a folder instead (editing the page without a build).
#include <span>
#include <string_view>

namespace rsms::view {

struct WebAsset {
  std::string_view name;     // "index.html", "view.js", "view.css"
  std::string_view content;  // the file's bytes as they were at build time
};

// Every embedded file (defined in the generated web_assets.cpp).
std::span<const WebAsset> web_assets();

}  // namespace rsms::view
