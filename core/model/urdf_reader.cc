// URDF -> RobotModel. urdfdom does the URDF semantics (link/joint graph,
// attribute parsing); TinyXML (which urdfdom itself is built on) handles what
// urdfdom does not know or does not keep: <capsule> geometry, our <tracer>
// extension element, material colours in full precision, and clear messages
// for actuated joints without limits.
//
// Vendor files are accepted as exported: links with mass 0 or without
// <inertial> on fixed joints become massless frames of their parent body,
// mesh visuals are kept for viewers, mesh collisions are left out of the
// physics (with a warning), and unknown elements and attributes (<gazebo>,
// <transmission>, dont_collapse, ...) are ignored, as urdfdom ignores them.
// docs/robot_urdf.md is the user's page for all of this.
//
// The reader's files: this one reads the file and runs urdfdom;
// urdf_preprocess.cc is the TinyXML pass before it; urdf_body_tree.cc and
// urdf_model_assembly.cc build the model from urdfdom's (UrdfModelBuilder).

#include <filesystem>
#include <fstream>
#include <mutex>
#include <sstream>
#include <string>
#include <system_error>
#include <utility>
#include <vector>

#include <console_bridge/console.h>
#include <urdf_parser/urdf_parser.h>

#include "core/common/error.h"
#include "core/model/robot_model.h"
#include "core/model/urdf_messages.h"
#include "core/model/urdf_model_builder.h"
#include "core/model/urdf_preprocess.h"

namespace tracer {

using urdf_internal::Fail;
using urdf_internal::Preprocess;
using urdf_internal::PreprocessResult;

namespace {

// urdfdom reports problems through console_bridge (to stderr by default) and
// returns a null model. Library code must not print, and the user needs the
// reason in the exception, so the messages are captured for the duration of
// one parse. console_bridge's handler is process-global: hence the mutex.
// When the parse succeeds, the captured warnings become model warnings.
class CapturingHandler : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_WARN) messages_.push_back(text);
  }
  const std::vector<std::string>& messages() const { return messages_; }
  std::string Joined() const {
    std::string s;
    for (const auto& m : messages_) s += (s.empty() ? "" : "; ") + m;
    return s;
  }

 private:
  std::vector<std::string> messages_;
};

std::mutex& UrdfParseMutex() {
  static std::mutex m;
  return m;
}

std::string ReadFileOrThrow(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) {
    throw InputError(path.string() + ": robot model file not found");
  }
  if (std::filesystem::is_directory(path, ec)) {
    throw InputError(path.string() + ": robot model path is a directory, expected a URDF file");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string() + ": robot model file cannot be opened");
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace

RobotModel RobotModel::FromUrdfString(const std::string& urdf_xml, const std::string& source_name) {
  PreprocessResult pre;
  const std::string xml = Preprocess(urdf_xml, source_name, &pre);

  urdf::ModelInterfaceSharedPtr parsed;
  std::vector<std::string> urdf_messages;
  std::string urdf_joined;
  {
    std::lock_guard<std::mutex> lock(UrdfParseMutex());
    CapturingHandler handler;
    console_bridge::OutputHandler* previous = console_bridge::getOutputHandler();
    console_bridge::useOutputHandler(&handler);
    try {
      parsed = urdf::parseURDF(xml);
    } catch (const std::exception& e) {
      console_bridge::useOutputHandler(previous);
      Fail(source_name, std::string("invalid URDF: ") + e.what());
    }
    console_bridge::useOutputHandler(previous);
    urdf_messages = handler.messages();
    urdf_joined = handler.Joined();
  }
  if (!parsed) {
    Fail(source_name, "invalid URDF" + (urdf_joined.empty() ? std::string() : ": " + urdf_joined));
  }
  UrdfModelBuilder builder(source_name, std::move(pre));
  RobotModel m = builder.Build(*parsed);
  for (const auto& msg : urdf_messages) m.warnings_.push_back(source_name + ": urdfdom: " + msg);
  m.Finalize(source_name);
  return m;
}

RobotModel RobotModel::FromUrdfFile(const std::filesystem::path& path) {
  const std::string text = ReadFileOrThrow(path);
  RobotModel m = FromUrdfString(text, path.string());
  m.source_path_ = path;
  return m;
}

}  // namespace tracer
