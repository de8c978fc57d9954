#include "engine/execute/failure.h"

namespace pushtamp::execute {

const char* ToString(Failure failure) {
  switch (failure) {
    case Failure::kGraspMissed: return "grasp_missed";
    case Failure::kSlip: return "slip";
    case Failure::kDropped: return "dropped";
    case Failure::kNeighbourDisturbed: return "neighbour_disturbed";
    case Failure::kUnplannedContact: return "unplanned_contact";
    case Failure::kTrackingError: return "tracking_error";
    case Failure::kForceLimit: return "force_limit";
    case Failure::kReleaseFailed: return "release_failed";
  }
  return "unknown";
}

std::vector<Failure> AllFailures() {
  return {Failure::kGraspMissed,       Failure::kSlip,          Failure::kDropped,   Failure::kNeighbourDisturbed,
          Failure::kUnplannedContact, Failure::kTrackingError, Failure::kForceLimit, Failure::kReleaseFailed};
}

}  // namespace pushtamp::execute
