// pddl domain and problem files (engine/pddl/parser): the input is a domain, then optionally a
// line ";;;; problem" and a problem for it (a pddl comment, so a seed is readable pddl)
#include <cstdint>
#include <string>

#include "engine/pddl/parser.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace pushtamp;
  const std::string text = fuzz::Text(data, size);
  const std::string mark = "\n;;;; problem\n";
  const size_t cut = text.find(mark);
  const std::string domain_text = text.substr(0, cut);
  fuzz::Load([&] {
    const pddl::Domain d = pddl::ParseDomain(domain_text, "fuzz-domain.pddl");
    if (cut == std::string::npos) return;
    const pddl::Problem p = pddl::ParseProblem(text.substr(cut + mark.size()), d, "fuzz-problem.pddl");
    pddl::CheckProblem(d, p);
  });
  // every input is a problem file too, against a fixed domain
  static const pddl::Domain base = pddl::ParseDomainFile(PUSHTAMP_TESTS_DIR "/pddl/malformed/base-domain.pddl");
  fuzz::Load([&] { pddl::ParseProblem(cut == std::string::npos ? text : text.substr(cut + mark.size()), base); });
  return 0;
}
