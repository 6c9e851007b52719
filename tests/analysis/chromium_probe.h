#pragma once
// Headless Chromium for the report tests: loads a page with a measuring
// script and returns the DOM Chromium built and, per figure, its layout box,
// how many of its marks have a geometry and the rendered width of its text.

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

namespace tracer::analysis::testing {

// Headless Chromium, as root: sandbox off, no GPU, a fresh profile, and every
// background service and the network off (a proxy nobody listens on), so the
// page must render from the file alone.
inline std::string ChromiumCommand(const std::filesystem::path& profile) {
  return "timeout 90 chromium --headless --no-sandbox --disable-gpu --disable-quic --no-first-run "
         "--disable-background-networking --disable-component-update --disable-sync --disable-extensions "
         "--proxy-server=http://127.0.0.1:9 --hide-scrollbars "
         "--user-data-dir=" +
         profile.string();
}

inline bool HaveChromium() { return std::system("command -v chromium >/dev/null 2>&1") == 0; }

// Measures every figure's layout from inside the page: figure size, marks
// with a non-empty box, and the rendered width of its text (fonts loaded).
inline constexpr const char* kProbe = R"JS(
<script>
(function () {
  const drawn = (list) => Array.from(list).filter((e) => {
    const b = e.getBBox();
    return b.width > 0 || b.height > 0;
  }).length;
  const out = [];
  for (const svg of document.querySelectorAll('svg.figure')) {
    const r = svg.getBoundingClientRect();
    let text = 0;
    for (const t of svg.querySelectorAll('text')) text += t.getComputedTextLength();
    out.push({id: svg.id, width: r.width, height: r.height, is_svg: svg instanceof SVGSVGElement,
              marks: svg.querySelectorAll('rect,path,polyline,circle,line').length,
              drawn: drawn(svg.querySelectorAll('rect,path,polyline,circle,line')),
              bars: drawn(svg.querySelectorAll('.bar')), points: drawn(svg.querySelectorAll('.pt')),
              paths: svg.querySelectorAll('.path').length, terrain: drawn(svg.querySelectorAll('.terrain rect')),
              lines: drawn(svg.querySelectorAll('.cap-line')), cap_points: drawn(svg.querySelectorAll('.cap-pt')),
              text_px: text});
  }
  const pre = document.createElement('pre');
  pre.id = 'probe';
  pre.hidden = true;
  pre.textContent = JSON.stringify(out);
  document.body.appendChild(pre);
})();
</script>
)JS";

// The <svg ...>...</svg> element whose root has id `id` (figures are not nested).
inline std::string SvgById(const std::string& doc, const std::string& id) {
  const std::size_t at = doc.find("id=\"" + id + "\"");
  if (at == std::string::npos) return "";
  const std::size_t open = doc.rfind("<svg", at);
  const std::size_t close = doc.find("</svg>", at);
  if (open == std::string::npos || close == std::string::npos) return "";
  return doc.substr(open, close + 6 - open);
}

struct ProbeResult {
  std::string dom;          ///< what --dump-dom printed
  nlohmann::json figures;   ///< one object per svg.figure, in page order
  std::string error;        ///< why it failed, or ""
};

/// Writes `html` with kProbe inserted before </body> next to it (as
/// probe_<name>), has Chromium dump the DOM it builds after load into
/// `scratch`, and parses what the probe measured.
inline ProbeResult ProbeInChromium(const std::filesystem::path& html, const std::filesystem::path& scratch) {
  ProbeResult r;
  std::filesystem::create_directories(scratch);
  std::ifstream in(html, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  std::string page = ss.str();
  page.insert(page.rfind("</body>"), kProbe);
  const std::filesystem::path probe = html.parent_path() / ("probe_" + html.filename().string());
  const std::filesystem::path dom = scratch / "probe_dom.html";
  std::ofstream(probe) << page;
  const std::string cmd = ChromiumCommand(scratch / "profile") + " --window-size=1280,3000 --dump-dom file://" +
                          probe.string() + " > " + dom.string() + " 2>/dev/null";
  if (std::system(cmd.c_str()) != 0) {
    r.error = "chromium failed: " + cmd;
    return r;
  }
  std::ifstream din(dom, std::ios::binary);
  std::stringstream ds;
  ds << din.rdbuf();
  r.dom = ds.str();
  const std::size_t a = r.dom.find("<pre id=\"probe\" hidden=\"\">");
  if (a == std::string::npos) {
    r.error = "the probe did not run";
    return r;
  }
  const std::size_t b = r.dom.find("</pre>", a);
  std::string json = r.dom.substr(a + 26, b - a - 26);
  for (const auto& [from, to] :
       std::vector<std::pair<std::string, std::string>>{{"&lt;", "<"}, {"&gt;", ">"}, {"&amp;", "&"}})
    for (std::size_t p = json.find(from); p != std::string::npos; p = json.find(from, p + to.size()))
      json.replace(p, from.size(), to);
  r.figures = nlohmann::json::parse(json);
  return r;
}

}  // namespace tracer::analysis::testing
