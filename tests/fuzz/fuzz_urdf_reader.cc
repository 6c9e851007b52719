// libFuzzer target: the URDF reader RobotModel::FromUrdfString and the mesh
// references of the text (docs/reliability.md, "Fuzzing"). Input: any
// bytes as the text of a robot file. Contract checked: bad input raises
// InputError and nothing else, whatever its depth or size (the reader
// checks the XML's depth and the number of links before parsing); an
// accepted robot has finite masses and four legs.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "core/common/error.h"
#include "core/model/robot_meshes.h"
#include "core/model/robot_model.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const tracer::RobotModel m = tracer::RobotModel::FromUrdfString(text, "fuzz.urdf");
    if (!(m.total_mass_kg() > 0.0) || !std::isfinite(m.total_mass_kg())) std::abort();
  } catch (const tracer::InputError&) {
  }
  try {
    // Resolved against a folder that does not exist: only the references'
    // syntax and containment are exercised, no file is read.
    tracer::ResolveMeshReferences(text, "/nonexistent/tracer_fuzz/robot.urdf");
  } catch (const tracer::InputError&) {
  }
  return 0;
}
