#pragma once

// what can go wrong when the simulated panda runs a plan or a push (engine/execute)
#include <string>
#include <vector>

namespace pushtamp::execute {

enum class Failure {
  kGraspMissed,         // the fingers closed without the cube between them
  kSlip,                // the cube moved in the hand beyond the slip tolerance while carried
  kDropped,             // the cube left the hand while carried
  kNeighbourDisturbed,  // a cube not being moved moved beyond the neighbour tolerance
  kUnplannedContact,    // the robot or the carried cube touched what it should not
  kTrackingError,       // a joint fell behind its trajectory beyond the tracking tolerance
  kForceLimit,          // a contact force passed the panda's collision threshold
  kReleaseFailed,       // the cube the hand let go moved with the hand (stuck to a pad)
};

// "grasp_missed", "slip", "dropped", "neighbour_disturbed", "unplanned_contact", "tracking_error",
// "force_limit", "release_failed": the status names of results.csv and the hybrid json
const char* ToString(Failure failure);
std::vector<Failure> AllFailures();

struct FailureEvent {
  Failure kind = Failure::kUnplannedContact;
  std::string what;  // readable: which bodies, how far, in which phase
  double t_s = 0.0;  // simulated time
};

}  // namespace pushtamp::execute
