#include "analysis/replay/replay_page.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <fstream>
#include <set>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "analysis/replay/replay_bundle.h"
#include "analysis/common/svg.h"
#include "core/common/error.h"
#include "core/common/output_file.h"

namespace tracer::analysis {
namespace {

using Json = nlohmann::ordered_json;

/// x with 5 significant digits (the nearest double to that decimal, which
/// the JSON writer then prints in full: "0.12346"); `flush` and smaller in
/// magnitude become 0; NaN and ±inf become null.
Json Num(double x, double flush = 0.0) {
  if (!std::isfinite(x)) return nullptr;
  if (std::fabs(x) < flush || x == 0.0) return 0;
  char buf[32];
  const auto w = std::to_chars(buf, buf + sizeof buf, x, std::chars_format::general, 5);
  double r = x;
  std::from_chars(buf, w.ptr, r);
  if (r == std::floor(r) && std::fabs(r) < 1e15) return static_cast<std::int64_t>(r);  // "3", not "3.0"
  return r;
}

constexpr double kFrameFlush = 1e-6;

template <std::size_t N>
Json Vec(const std::array<double, N>& v, double flush) {
  Json a = Json::array();
  for (double x : v) a.push_back(Num(x, flush));
  return a;
}

std::string Base64(std::string_view bytes) {
  static constexpr char kAlphabet[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const unsigned v = (static_cast<unsigned char>(bytes[i]) << 16) | (static_cast<unsigned char>(bytes[i + 1]) << 8) |
                       static_cast<unsigned char>(bytes[i + 2]);
    out += kAlphabet[(v >> 18) & 63];
    out += kAlphabet[(v >> 12) & 63];
    out += kAlphabet[(v >> 6) & 63];
    out += kAlphabet[v & 63];
  }
  if (i < bytes.size()) {
    unsigned v = static_cast<unsigned char>(bytes[i]) << 16;
    if (i + 1 < bytes.size()) v |= static_cast<unsigned char>(bytes[i + 1]) << 8;
    out += kAlphabet[(v >> 18) & 63];
    out += kAlphabet[(v >> 12) & 63];
    out += i + 1 < bytes.size() ? kAlphabet[(v >> 6) & 63] : '=';
    out += '=';
  }
  return out;
}

bool IsColour(const std::string& c) {
  if (c.size() != 7 || c[0] != '#') return false;
  for (std::size_t i = 1; i < 7; ++i)
    if (!std::isxdigit(static_cast<unsigned char>(c[i]))) return false;
  return true;
}

/// Distinct, light enough for the robot to stand out; used for materials
/// given without a colour.
constexpr const char* kMaterialPalette[] = {"#a7b8a1", "#c9a46c", "#8fb3c9", "#c98f8f", "#b7a6cf", "#d6c97a",
                                            "#8fc9b4", "#a89f94"};


std::string Title(const ReplayData& d) {
  if (!d.title.empty()) return d.title;
  std::string t = "Episode " + std::to_string(d.episode_id);
  std::string rest;
  for (const std::string* s : {&d.experiment, &d.condition, &d.context})
    if (!s->empty()) rest += (rest.empty() ? "" : " / ") + *s;
  return rest.empty() ? t : t + ": " + rest;
}

Json BuildJson(const ReplayData& d) {
  Json j;
  j["title"] = Title(d);
  j["experiment"] = d.experiment;
  j["condition"] = d.condition;
  j["context"] = d.context;
  j["episode_id"] = d.episode_id;
  j["outcome"] = d.outcome;
  j["urdf_text"] = d.urdf_text;
  Json meshes = Json::object();
  for (const auto& [path, bytes] : d.mesh_files) meshes[path] = Base64(bytes);
  j["mesh_files"] = std::move(meshes);
  j["joint_names"] = d.joint_names;

  const ReplayTerrain& t = d.terrain;
  Json terrain;
  terrain["nx"] = t.nx;
  terrain["ny"] = t.ny;
  terrain["spacing_m"] = Num(t.spacing_m);
  terrain["origin_x_m"] = Num(t.origin_x_m);
  terrain["origin_y_m"] = Num(t.origin_y_m);
  Json heights = Json::array();
  for (double h : t.heights_m) heights.push_back(Num(h, 1e-7));
  terrain["heights_m"] = std::move(heights);
  terrain["material_id"] = t.material_id;
  Json mats = Json::array();
  for (std::size_t i = 0; i < t.materials.size(); ++i) {
    const ReplayMaterial& m = t.materials[i];
    mats.push_back(Json{{"name", m.name},
                        {"friction", Num(m.friction)},
                        {"stiffness_Npm", Num(m.stiffness_Npm)},
                        {"colour", m.colour.empty() ? std::string(kMaterialPalette[i % std::size(kMaterialPalette)])
                                                    : m.colour}});
  }
  terrain["materials"] = std::move(mats);
  j["terrain"] = std::move(terrain);
  j["goal_xy_m"] = Json::array({Num(d.goal_xy_m[0]), Num(d.goal_xy_m[1])});
  j["success_radius_m"] = Num(d.success_radius_m);

  const ReplayFrames& f = d.frames;
  Json frames;
  frames["dt_s"] = Num(f.dt_s);
  Json ts = Json::array(), p = Json::array(), q = Json::array(), qr = Json::array(), feet = Json::array();
  for (std::size_t i = 0; i < f.t_s.size(); ++i) {
    ts.push_back(Num(f.t_s[i], kFrameFlush));
    p.push_back(Vec(f.base_p_W[i], kFrameFlush));
    q.push_back(Vec(f.base_q_WB[i], kFrameFlush));
    Json row = Json::array();
    for (double x : f.q_rad[i]) row.push_back(Num(x, kFrameFlush));
    qr.push_back(std::move(row));
    if (!f.feet.empty()) {
      Json four = Json::array();
      for (const ReplayFoot& foot : f.feet[i])
        four.push_back(Json{{"p_W", Vec(foot.p_W, kFrameFlush)},
                            {"contact", foot.contact},
                            {"f_W_N", Vec(foot.f_W_N, kFrameFlush)}});
      feet.push_back(std::move(four));
    }
  }
  frames["t_s"] = std::move(ts);
  frames["base_p_W"] = std::move(p);
  frames["base_q_WB"] = std::move(q);
  frames["q_rad"] = std::move(qr);
  frames["feet"] = std::move(feet);
  j["frames"] = std::move(frames);

  Json decisions;
  Json dts = Json::array();
  for (double x : d.decisions.t_s) dts.push_back(Num(x));
  decisions["t_s"] = std::move(dts);
  Json series = Json::array();
  for (const ReplaySeries& s : d.decisions.series) {
    Json values = Json::array();
    for (const std::optional<double>& v : s.values) values.push_back(v ? Num(*v) : Json(nullptr));
    series.push_back(Json{{"name", s.name}, {"unit", s.unit}, {"values", std::move(values)}});
  }
  decisions["series"] = std::move(series);
  j["decisions"] = std::move(decisions);
  return j;
}

}  // namespace

void ValidateReplayData(const ReplayData& d) {
  std::vector<std::string> issues;
  auto issue = [&](const std::string& s) { issues.push_back(s); };
  auto size_is = [&](const char* what, std::size_t got, std::size_t want) {
    if (got != want) issue(std::string(what) + " has " + std::to_string(got) + " entries, expected " + std::to_string(want));
  };

  if (d.urdf_text.find_first_not_of(" \t\r\n") == std::string::npos) issue("urdf_text is empty");

  const ReplayTerrain& t = d.terrain;
  if (t.nx < 0 || t.ny < 0) {
    issue("terrain.nx and terrain.ny must be >= 0");
  } else {
    const std::size_t n = static_cast<std::size_t>(t.nx) * static_cast<std::size_t>(t.ny);
    size_is("terrain.heights_m", t.heights_m.size(), n);
    if (!t.material_id.empty()) size_is("terrain.material_id", t.material_id.size(), n);
    if (n > 0 && !(t.spacing_m > 0.0 && std::isfinite(t.spacing_m))) issue("terrain.spacing_m must be > 0");
    const int n_mat = std::max<int>(1, static_cast<int>(t.materials.size()));
    for (std::size_t i = 0; i < t.material_id.size(); ++i) {
      if (t.material_id[i] < 0 || t.material_id[i] >= n_mat) {
        issue("terrain.material_id[" + std::to_string(i) + "] = " + std::to_string(t.material_id[i]) +
              " is not an index into terrain.materials (" + std::to_string(t.materials.size()) + " entries)");
        break;
      }
    }
  }
  for (std::size_t i = 0; i < t.materials.size(); ++i)
    if (!t.materials[i].colour.empty() && !IsColour(t.materials[i].colour))
      issue("terrain.materials[" + std::to_string(i) + "].colour \"" + t.materials[i].colour + "\" is not #rrggbb");

  const ReplayFrames& f = d.frames;
  const std::size_t n = f.t_s.size();
  size_is("frames.base_p_W", f.base_p_W.size(), n);
  size_is("frames.base_q_WB", f.base_q_WB.size(), n);
  size_is("frames.q_rad", f.q_rad.size(), n);
  if (!f.feet.empty()) size_is("frames.feet", f.feet.size(), n);
  for (std::size_t i = 0; i < f.q_rad.size(); ++i) {
    if (f.q_rad[i].size() != d.joint_names.size()) {
      issue("frames.q_rad[" + std::to_string(i) + "] has " + std::to_string(f.q_rad[i].size()) +
            " angles, expected one per joint_names entry (" + std::to_string(d.joint_names.size()) + ")");
      break;
    }
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(f.t_s[i]) || (i > 0 && f.t_s[i] < f.t_s[i - 1])) {
      issue("frames.t_s[" + std::to_string(i) + "] is not finite or smaller than the previous time");
      break;
    }
  }
  std::set<std::string> names;
  for (const std::string& j : d.joint_names)
    if (!names.insert(j).second) issue("joint_names lists \"" + j + "\" twice");

  for (std::size_t k = 0; k < d.decisions.series.size(); ++k) {
    const ReplaySeries& s = d.decisions.series[k];
    if (s.values.size() != d.decisions.t_s.size())
      issue("decisions.series[" + std::to_string(k) + "] (\"" + s.name + "\") has " + std::to_string(s.values.size()) +
            " values, expected one per decisions.t_s entry (" + std::to_string(d.decisions.t_s.size()) + ")");
  }

  if (!issues.empty()) {
    std::string msg = "replay data is inconsistent:";
    for (const std::string& s : issues) msg += "\n  " + s;
    throw InputError(msg);
  }
}

std::string RenderReplayJson(const ReplayData& data) {
  ValidateReplayData(data);
  return BuildJson(data).dump(-1, ' ', false, Json::error_handler_t::replace);
}

std::string RenderReplayPage(const ReplayData& data) {
  std::string json = RenderReplayJson(data);
  // '<' occurs only inside JSON strings, where \u003c means the same: no
  // "</script>" or "<!--" can reach the HTML parser.
  std::string embedded;
  embedded.reserve(json.size() + json.size() / 50);
  for (char c : json) {
    if (c == '<')
      embedded += "\\u003c";
    else
      embedded += c;
  }
  const std::string title = svg::Escape(Title(data));

  const std::string_view tpl = replay_bundle::Template();
  const std::string_view css = replay_bundle::Css(), js = replay_bundle::Js();
  std::string page;
  page.reserve(tpl.size() + css.size() + js.size() + embedded.size() + 2 * title.size());
  std::size_t pos = 0;
  while (pos < tpl.size()) {
    const std::size_t open = tpl.find("{{", pos);
    const std::size_t close = open == std::string_view::npos ? open : tpl.find("}}", open);
    if (close == std::string_view::npos) {
      page.append(tpl.substr(pos));
      break;
    }
    page.append(tpl.substr(pos, open - pos));
    const std::string_view key = tpl.substr(open + 2, close - open - 2);
    if (key == "TITLE") page += title;
    else if (key == "STYLE") page.append(css);
    else if (key == "DATA") page += embedded;
    else if (key == "SCRIPT") page.append(js);
    else page.append(tpl.substr(open, close + 2 - open));
    pos = close + 2;
  }
  return page;
}

void WriteReplayPage(const ReplayData& data, const std::filesystem::path& root, const std::filesystem::path& folder) {
  WriteFileUnder(root, folder / "index.html", RenderReplayPage(data), "the replay page");
}

}  // namespace tracer::analysis
