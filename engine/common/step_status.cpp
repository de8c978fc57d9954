#include "engine/common/step_status.h"

namespace pushtamp {

const char* ToString(StepStatus s) {
  switch (s) {
    case StepStatus::IN_PROGRESS: return "IN_PROGRESS";
    case StepStatus::SOLVED: return "SOLVED";
    case StepStatus::FAILED: return "FAILED";
    case StepStatus::TIMEOUT: return "TIMEOUT";
  }
  return "?";
}

}  // namespace pushtamp
