#pragma once
// The offline replay page of one episode (docs/replay.md): one HTML file
// with the three.js app and its stylesheet inlined and the episode embedded
// as JSON. Nothing is fetched when it is viewed; it works from file://.

#include <filesystem>
#include <string>

#include "analysis/replay/replay_data.h"

namespace tracer::analysis {

/// Throws InputError naming every inconsistency: array sizes that disagree
/// (frames, terrain grid, decision series), a q_rad row whose size is not
/// joint_names.size(), decreasing or non-finite frame times, a material_id
/// outside materials, a colour that is not "#rrggbb", an empty urdf_text.
void ValidateReplayData(const ReplayData& data);

/// The JSON the page embeds (compact; frame, terrain and series numbers
/// rounded to 5 significant digits, |x| < 1e-6 in frames written as 0,
/// non-finite numbers as null, mesh files base64-encoded). Validates first.
std::string RenderReplayJson(const ReplayData& data);

/// The whole page. The JSON sits in <script type="application/json"
/// id="replay-data"> with every '<' written as \u003c, so no string in the
/// data (a URDF comment, a name) can close the element. Validates first.
std::string RenderReplayPage(const ReplayData& data);

/// Writes root/folder/index.html (folder may be empty), creating folders as
/// needed, without following a symbolic link anywhere below `root`
/// (core/common/output_file.h), atomically. Throws InputError when it
/// cannot be written.
void WriteReplayPage(const ReplayData& data, const std::filesystem::path& root,
                     const std::filesystem::path& folder = {});

}  // namespace tracer::analysis
