#include "core/trial/records.h"

#include "core/common/check.h"

namespace tracer {

const char* ToString(EpisodeStatus s) {
  switch (s) {
    case EpisodeStatus::kDone: return "done";
    case EpisodeStatus::kFailed: return "failed";
    case EpisodeStatus::kTimeout: return "timeout";
  }
  return "failed";
}

EpisodeStatus ParseEpisodeStatus(const std::string& text) {
  for (EpisodeStatus s : {EpisodeStatus::kDone, EpisodeStatus::kFailed, EpisodeStatus::kTimeout})
    if (text == ToString(s)) return s;
  TRACER_CHECK_MSG(false, "unknown episode status '" << text << "'");
  return EpisodeStatus::kFailed;
}

void EpisodeRecord::Fail(EpisodeStatus why_status, const std::string& reason) {
  status = why_status;
  result.outcome = EpisodeOutcome::kFailed;
  result.success = false;
  result.failure_reason = reason;
}

}  // namespace tracer
