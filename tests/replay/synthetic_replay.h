#pragma once
// A synthetic episode for the replay tests: the Go2 URDF, a 3 m x 1.5 m
// terrain grid with two materials, `duration_s` of frames at 50 Hz in which
// the base walks 0.5 m forward per 3 s while the legs swing sinusoidally in
// a trot (diagonal pairs alternate stance), and decisions at 5 Hz.
// with_meshes: the base link also gets a <visual> mesh (a binary STL box,
// embedded in mesh_files) and FL_hip one whose file is not embedded.

#include "analysis/replay/replay_data.h"

namespace tracer::analysis::testing {

ReplayData MakeSyntheticReplay(double duration_s = 3.0, bool with_meshes = false);

/// A binary STL of an axis-aligned box centred on the origin.
std::string BoxStl(double sx, double sy, double sz);

}  // namespace tracer::analysis::testing
