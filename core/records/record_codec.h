#pragma once
// EpisodeRecord <-> JSON, for the pipe between worker processes and the
// single writer. Doubles are written with round-trip precision, so a record
// that crosses the pipe is bit-identical to one written in process.

#include <string>

#include "core/records/records.h"

namespace tracer {

std::string EncodeEpisode(const EpisodeRecord& r);
/// Throws InvariantError on malformed input (it only ever comes from us).
EpisodeRecord DecodeEpisode(const std::string& text);

}  // namespace tracer
