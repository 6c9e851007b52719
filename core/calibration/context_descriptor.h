#pragma once
// φ(c): what the calibrated Objective knows of a context before the episode
// starts — the terrain along the straight path to the goal, read from the
// height map the physics uses, and the designer-known ground and payload
// descriptors (ContextFeatures). The same function serves the plugin (at
// Reset) and the fit (rebuilding each stored context), so the model is
// trained on exactly the features it is later given.

#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/layers/messages.h"

namespace tracer {
class TerrainMap;
}

namespace tracer::calibration {

/// Names of φ's components, in order:
///   path_slope_rad    atan of the height change start → goal over the distance
///   path_roughness_m  RMS of the heights about that straight line (three
///                     lines 0.15 m apart, the width of the feet)
///   path_max_step_m   largest height change between samples 2 cm apart
///   min_friction      ContextFeatures::min_friction
///   max_compliance_mm_per_N  1e3 × ContextFeatures::max_compliance_m_per_N
///   payload_kg        ContextFeatures::payload_kg
const std::vector<std::string>& ContextDescriptorNames();

/// φ(c) for a walk from `start` to `goal` (world x, y) on `terrain`.
std::vector<double> ContextDescriptor(const TerrainMap& terrain, const ContextFeatures& context,
                                      const Eigen::Vector2d& start, const Eigen::Vector2d& goal);

}  // namespace tracer::calibration
