// The TinyXML pass of the URDF reader (see urdf_preprocess.h). It edits the
// document only where urdfdom would refuse it (<capsule> becomes <cylinder>)
// and otherwise leaves urdfdom's semantics to urdfdom.

#include "core/model/urdf_preprocess.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <locale>
#include <optional>
#include <sstream>
#include <string_view>

#include <tinyxml.h>

#include "core/model/urdf_messages.h"

namespace tracer::urdf_internal {

namespace {

bool ReadDoubleAttribute(const TiXmlElement* e, const char* name, double* out) {
  const char* s = e->Attribute(name);
  if (s == nullptr) return false;
  std::istringstream is(s);
  is.imbue(std::locale::classic());
  double v = 0.0;
  is >> v;
  if (is.fail() || !std::isfinite(v)) return false;
  is >> std::ws;
  if (!is.eof()) return false;
  *out = v;
  return true;
}

template <int N>
bool ReadVectorAttribute(const TiXmlElement* e, const char* name, Eigen::Matrix<double, N, 1>* out) {
  const char* s = e->Attribute(name);
  if (s == nullptr) return false;
  std::istringstream is(s);
  is.imbue(std::locale::classic());
  Eigen::Matrix<double, N, 1> v;
  for (int i = 0; i < N; ++i) {
    is >> v[i];
    if (is.fail() || !std::isfinite(v[i])) return false;
  }
  is >> std::ws;
  if (!is.eof()) return false;
  *out = v;
  return true;
}

bool ReadVector3Attribute(const TiXmlElement* e, const char* name, Eigen::Vector3d* out) {
  return ReadVectorAttribute<3>(e, name, out);
}

const char* GeometryTag(int kind) { return kind == kCollision ? "collision" : "visual"; }

// TinyXML parses, prints and frees elements recursively, and the body tree
// is walked recursively from the root: the depth of the XML and the number
// of links and joints are checked first, in one flat pass over the text, so
// that a small file cannot exhaust the stack.
void CheckShape(const std::string& xml, const std::string& source) {
  int depth = 0, links = 0, joints = 0, line = 1;
  // Comments, CDATA, declarations and processing instructions hold no
  // elements: the index past the one starting at `i`, or `i` when none does.
  auto skip_special = [&](std::size_t i) {
    for (const auto& [open, close] : {std::pair<std::string_view, std::string_view>{"<!--", "-->"},
                                      {"<![CDATA[", "]]>"}, {"<?", "?>"}, {"<!", ">"}})
      if (xml.compare(i, open.size(), open) == 0) {
        const std::size_t end = xml.find(close, i + open.size());
        return end == std::string::npos ? xml.size() : end + close.size();
      }
    return i;
  };
  for (std::size_t i = 0; i < xml.size(); ++i) {
    if (xml[i] == '\n') ++line;
    if (xml[i] != '<') continue;
    if (const std::size_t past = skip_special(i); past != i) {
      line += static_cast<int>(std::count(xml.begin() + static_cast<std::ptrdiff_t>(i),
                                          xml.begin() + static_cast<std::ptrdiff_t>(past), '\n'));
      i = past - 1;
      continue;
    }
    const bool closing = i + 1 < xml.size() && xml[i + 1] == '/';
    std::size_t j = i + (closing ? 2 : 1);
    const std::size_t name_start = j;
    while (j < xml.size() && !std::isspace(static_cast<unsigned char>(xml[j])) && xml[j] != '>' && xml[j] != '/') ++j;
    const std::string_view name(xml.data() + name_start, j - name_start);
    for (char quote = 0; j < xml.size(); ++j) {  // to the tag's end, quotes respected
      if (xml[j] == '\n') ++line;
      if (quote != 0) {
        if (xml[j] == quote) quote = 0;
      } else if (xml[j] == '"' || xml[j] == '\'') {
        quote = xml[j];
      } else if (xml[j] == '>') {
        break;
      }
    }
    const bool self_closing = xml[j - 1] == '/';
    i = j;
    if (closing) {
      --depth;
      continue;
    }
    if (name == "link") ++links;
    if (name == "joint") ++joints;
    if (!self_closing && ++depth > kMaxUrdfDepth)
      Fail(source, "XML nested deeper than " + std::to_string(kMaxUrdfDepth) + " elements (line " +
                       std::to_string(line) + "); a URDF needs a handful");
  }
  if (links > kMaxUrdfLinks || joints > kMaxUrdfLinks)
    Fail(source, std::to_string(links) + " links and " + std::to_string(joints) + " joints, above the limit of " +
                     std::to_string(kMaxUrdfLinks) + " each");
}

/// The document's <robot> element; the XML must parse and have it as root.
TiXmlElement* ParseRobot(const std::string& xml, const std::string& source, TiXmlDocument* doc) {
  CheckShape(xml, source);
  doc->Parse(xml.c_str(), nullptr, TIXML_ENCODING_UTF8);
  if (doc->Error()) {
    std::ostringstream os;
    os << "malformed XML at line " << doc->ErrorRow() << ", column " << doc->ErrorCol() << ": "
       << doc->ErrorDesc();
    Fail(source, os.str());
  }
  TiXmlElement* robot = doc->RootElement();
  if (robot == nullptr || std::string(robot->Value()) != "robot") {
    Fail(source, "expected a <robot> root element");
  }
  return robot;
}

/// <material> colour: <color rgba="r g b a"/> with four numbers in [0, 1]
/// (what urdfdom accepts), else none.
std::optional<Eigen::Vector4d> MaterialRgba(const TiXmlElement* material) {
  const TiXmlElement* c = material->FirstChildElement("color");
  Eigen::Vector4d rgba;
  if (c == nullptr || !ReadVectorAttribute<4>(c, "rgba", &rgba)) return std::nullopt;
  if (rgba.minCoeff() < 0.0 || rgba.maxCoeff() > 1.0) return std::nullopt;
  return rgba;
}

/// Whether urdfdom would keep an inline <material> (a colour or a texture).
bool MaterialDefined(const TiXmlElement* material) {
  const TiXmlElement* t = material->FirstChildElement("texture");
  return MaterialRgba(material).has_value() || (t != nullptr && t->Attribute("filename") != nullptr);
}

/// Material colours by name. Resolved the way urdfdom resolves them: a
/// robot-level <material> of that name wins; otherwise a defined inline
/// material is used and becomes known by its name to the links that follow.
using MaterialColours = std::map<std::string, std::optional<Eigen::Vector4d>>;

MaterialColours RobotMaterials(TiXmlElement* robot) {
  MaterialColours materials;
  for (TiXmlElement* mat = robot->FirstChildElement("material"); mat;
       mat = mat->NextSiblingElement("material")) {
    if (const char* n = mat->Attribute("name")) materials.emplace(n, MaterialRgba(mat));
  }
  return materials;
}

/// The colour of the <visual> element `el`, if its material has one.
void ReadVisualColour(TiXmlElement* el, const GeometryKey& key, MaterialColours* materials,
                      PreprocessResult* out) {
  TiXmlElement* mat = el->FirstChildElement("material");
  if (mat == nullptr) return;
  const char* mn = mat->Attribute("name");
  if (mn == nullptr) return;
  auto it = materials->find(mn);
  if (it == materials->end() && MaterialDefined(mat)) {
    it = materials->emplace(mn, MaterialRgba(mat)).first;
  }
  if (it != materials->end() && it->second) {
    out->visual_rgba[key] = *it->second;
  }
}

/// A <capsule> in the <collision> or <visual> element `el` becomes a
/// <cylinder> with the same attributes, which urdfdom accepts; the builder
/// finds it under `key`. `link_attr` is the link's name attribute (or null).
void RewriteCapsule(TiXmlElement* el, const GeometryKey& key, const char* link_attr, const std::string& source,
                    PreprocessResult* out) {
  TiXmlElement* geom = el->FirstChildElement("geometry");
  if (geom == nullptr) return;
  TiXmlElement* cap = geom->FirstChildElement("capsule");
  if (cap == nullptr) return;
  CapsuleSpec spec;
  if (!ReadDoubleAttribute(cap, "radius", &spec.radius_m) || !ReadDoubleAttribute(cap, "length", &spec.length_m)) {
    const auto& [link_name, kind, k] = key;
    Fail(source, "link '" + (link_attr ? link_name : std::string("?")) + "' <" + GeometryTag(kind) + "> " +
                     std::to_string(k) + ": <capsule> needs numeric radius and length attributes");
  }
  out->capsules[key] = spec;
  cap->SetValue("cylinder");
}

/// Every link's <collision> and <visual> elements, in document order:
/// visual colours and capsules.
void ReadLinkGeometry(TiXmlElement* robot, const std::string& source, PreprocessResult* out) {
  MaterialColours materials = RobotMaterials(robot);
  for (TiXmlElement* link = robot->FirstChildElement("link"); link;
       link = link->NextSiblingElement("link")) {
    const char* name = link->Attribute("name");
    const std::string link_name = name ? name : "";
    for (int kind : {kCollision, kVisual}) {
      const char* tag = GeometryTag(kind);
      int k = 0;
      for (TiXmlElement* el = link->FirstChildElement(tag); el; el = el->NextSiblingElement(tag), ++k) {
        const GeometryKey key{link_name, kind, k};
        if (kind == kVisual) ReadVisualColour(el, key, &materials, out);
        RewriteCapsule(el, key, name, source, out);
      }
    }
  }
}

/// Actuated joints need <limit effort velocity>. urdfdom refuses a revolute
/// joint without <limit> in its own words and accepts a continuous one; both
/// get the same message here, naming the joint.
void CheckJointLimits(TiXmlElement* robot, const std::string& source) {
  for (TiXmlElement* j = robot->FirstChildElement("joint"); j; j = j->NextSiblingElement("joint")) {
    const char* type = j->Attribute("type");
    if (type == nullptr) continue;  // urdfdom reports it
    const std::string t = type;
    if (t != "revolute" && t != "continuous") continue;
    const char* name = j->Attribute("name");
    const std::string where = std::string("joint '") + (name ? name : "?") + "' <limit>";
    const TiXmlElement* lim = j->FirstChildElement("limit");
    if (lim == nullptr) {
      Fail(source, where + ": missing; actuated joints need <limit effort=\"..\" velocity=\"..\"/> "
                           "(revolute joints also lower=\"..\" upper=\"..\"); the simulator clips "
                           "torque and speed to them");
    }
    for (const char* attr : {"effort", "velocity"}) {
      if (lim->Attribute(attr) == nullptr) {
        Fail(source, where + ": " + attr + " missing; actuated joints need <limit effort=\"..\" "
                             "velocity=\"..\"/> (torque limit in N m, speed limit in rad/s)");
      }
    }
  }
}

/// <tracer>: home poses (a default and per leg) and body damping.
void ReadTracerExtension(TiXmlElement* robot, const std::string& source, TracerExtension* ext) {
  TiXmlElement* tr = robot->FirstChildElement("tracer");
  if (tr == nullptr) return;
  for (TiXmlElement* hp = tr->FirstChildElement("home_pose"); hp; hp = hp->NextSiblingElement("home_pose")) {
    Eigen::Vector3d q;
    if (!ReadVector3Attribute(hp, "q_leg_rad", &q)) {
      Fail(source, "<tracer><home_pose>: q_leg_rad must hold three numbers (hip thigh calf, rad)");
    }
    if (const char* leg = hp->Attribute("leg")) {
      ext->leg_home[leg] = q;
    } else {
      ext->has_default_home = true;
      ext->default_home = q;
    }
  }
  if (TiXmlElement* bd = tr->FirstChildElement("body_damping")) {
    if ((bd->Attribute("linear") && !ReadDoubleAttribute(bd, "linear", &ext->body_linear_damping)) ||
        (bd->Attribute("angular") && !ReadDoubleAttribute(bd, "angular", &ext->body_angular_damping)) ||
        ext->body_linear_damping < 0.0 || ext->body_angular_damping < 0.0) {
      Fail(source, "<tracer><body_damping>: linear and angular must be numbers >= 0");
    }
  }
}

}  // namespace

std::string Preprocess(const std::string& xml, const std::string& source, PreprocessResult* out) {
  TiXmlDocument doc;
  TiXmlElement* robot = ParseRobot(xml, source, &doc);
  ReadLinkGeometry(robot, source, out);
  CheckJointLimits(robot, source);
  ReadTracerExtension(robot, source, &out->ext);
  TiXmlPrinter printer;
  doc.Accept(&printer);
  return printer.CStr();
}

}  // namespace tracer::urdf_internal
