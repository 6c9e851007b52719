#pragma once
// The replay page's web app, compiled into tracer: defined in the source
// that analysis/replay/web/build.mjs generates at build time (esbuild bundle
// of analysis/replay/web, npm packages pinned by its package-lock.json).
// Internal to replay_page.cc and its tests.

#include <string_view>

namespace tracer::analysis::replay_bundle {

/// src/page.html with the placeholders {{TITLE}}, {{STYLE}}, {{DATA}}, {{SCRIPT}}.
std::string_view Template();
/// style.css with uPlot's stylesheet, minified.
std::string_view Css();
/// The app (src/main.js with three.js, urdf-loader and uPlot), one minified IIFE.
std::string_view Js();

}  // namespace tracer::analysis::replay_bundle
