// plan files (engine/pddl/plan: ipc plan text), validated on the grounded task and lifted
#include <cstdint>
#include <string>

#include "engine/pddl/parser.h"
#include "engine/pddl/plan.h"
#include "engine/pddl/task.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace pushtamp;
  struct Fixed {
    pddl::Domain d;
    pddl::Problem p;
    pddl::Task t;
  };
  static const Fixed f = [] {
    Fixed x;
    x.d = pddl::ParseDomainFile(PUSHTAMP_TESTS_DIR "/pddl/tasks/gripper-domain.pddl");
    x.p = pddl::ParseProblemFile(PUSHTAMP_TESTS_DIR "/pddl/tasks/gripper-4balls.pddl", x.d);
    x.t = pddl::BuildTask(x.d, x.p);
    return x;
  }();
  fuzz::Load([&] {
    const std::vector<std::string> steps = pddl::ParsePlanText(fuzz::Text(data, size));
    pddl::ValidatePlan(f.t, steps);
    pddl::ValidatePlanLifted(f.d, f.p, steps);
  });
  return 0;
}
