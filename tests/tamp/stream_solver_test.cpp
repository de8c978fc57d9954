#include "engine/tamp/stream_solver.h"

#include <gtest/gtest.h>

#include "engine/pddl/parser.h"

namespace pushtamp::tamp {
namespace {

// a toy domain: an item is done once a path for it is known; paths come from a stream whose
// straight try may fail and whose costly fallback may succeed
const char* kDomain = R"(
(define (domain toy)
  (:requirements :strips :negative-preconditions :derived-predicates :existential-preconditions)
  (:predicates (Item ?x) (Path ?x ?m) (Done ?x) (Clear ?x ?y) (Blocked ?x))
  (:derived (Blocked ?x) (exists (?y) (and (Item ?x) (Item ?y) (not (Done ?y)) (not (Clear ?x ?y)))))
  (:action go :parameters (?x ?m)
    :precondition (and (Item ?x) (Path ?x ?m) (not (Done ?x)) (not (Blocked ?x)))
    :effect (Done ?x)))
)";
const char* kStreams = R"(
(define (stream toy)
  (:stream plan-path :inputs (?x) :domain (Item ?x) :outputs (?m) :certified (Path ?x ?m))
  (:stream test-clear :inputs (?x ?y) :domain (and (Item ?x) (Item ?y)) :certified (Clear ?x ?y)))
)";

struct Toy {
  pddl::Domain domain = pddl::ParseDomain(kDomain);
  StreamFile streams = ParseStreams(kStreams);
  StreamRegistry registry;
  StreamProblem problem;
  int costly_calls = 0;

  // items: name -> (straight try works, fallback works); blocked (x, y): x waits for y
  Toy(const std::vector<std::tuple<std::string, bool, bool>>& items, const std::vector<std::pair<std::string, std::string>>& blocked) {
    std::vector<pddl::Condition> goals;
    for (const auto& [name, straight, fallback] : items) {
      Value v;
      v.name = name;
      problem.objects.emplace_back(name, std::make_shared<const Value>(v));
      problem.init.push_back({"item", {name}, {}});
      goals.push_back(pddl::Condition::MakeAtom("done", {name}));
    }
    problem.goal = pddl::Condition::And(std::move(goals));
    registry["plan-path"] = {[this, items](const std::vector<ValuePtr>& in) {
                               bool straight = false, fallback = false;
                               for (const auto& [name, s, f] : items) {
                                 if (name == in[0]->name) straight = s, fallback = f;
                               }
                               auto result = [](bool ok) {
                                 return ok ? std::vector<std::vector<ValuePtr>>{{std::make_shared<const Value>()}}
                                           : std::vector<std::vector<ValuePtr>>{};
                               };
                               return FallbackGenerator([=] { return result(straight); },
                                                        [=, this] {
                                                          ++costly_calls;
                                                          return result(fallback);
                                                        });
                             },
                             3};
    registry["test-clear"] = {[blocked](const std::vector<ValuePtr>& in) {
                                return TestGenerator([=] {
                                  for (const auto& [x, y] : blocked) {
                                    if (in[0]->name == x && in[1]->name == y) return false;
                                  }
                                  return true;
                                });
                              },
                              0};
  }

  // the items in the order the plan does them, in `order` when given
  Status Solve(Algorithm algorithm, bool negate_tests, std::vector<std::string>* order = nullptr) {
    AlgorithmOptions o;
    o.algorithm = algorithm;
    o.time_limit_s = 10.0;
    o.negate_tests = negate_tests;
    o.eager_streams = {"test-clear"};
    StreamSolver solver(domain, streams, registry, problem, o);
    const Status s = solver.solve();
    if (order) {
      for (const GAction& a : solver.plan()) order->push_back(solver.object(a.args[0]).name);
    }
    return s;
  }
};

TEST(StreamSolver, ACostlyFallbackRunsOnlyWhereNoPlanDoesWithoutIt) {
  // a's straight try fails, b's works: the fallback runs for a alone, and the plan uses it
  Toy toy({{"a", false, true}, {"b", true, true}}, {});
  EXPECT_EQ(toy.Solve(Algorithm::kAdaptive, true), Status::SOLVED);
  EXPECT_EQ(toy.costly_calls, 1);
}

TEST(StreamSolver, AFailedFallbackIsAProofNotATimeout) {
  Toy toy({{"a", false, false}}, {});
  EXPECT_EQ(toy.Solve(Algorithm::kAdaptive, true), Status::FAILED);
  EXPECT_EQ(toy.Solve(Algorithm::kIncremental, false), Status::FAILED);
}

TEST(StreamSolver, NegatedTestsKeepTheOrderThatTheirFailuresForce) {
  // a waits for b (the test (clear a b) fails): b goes first, with negated tests or without
  for (bool negate : {true, false}) {
    Toy toy({{"a", true, true}, {"b", true, true}}, {{"a", "b"}});
    std::vector<std::string> order;
    ASSERT_EQ(toy.Solve(Algorithm::kAdaptive, negate, &order), Status::SOLVED) << "negate " << negate;
    EXPECT_EQ(order, (std::vector<std::string>{"b", "a"})) << "negate " << negate;
  }
  // each waits for the other: no order works
  for (bool negate : {true, false}) {
    Toy toy({{"a", true, true}, {"b", true, true}}, {{"a", "b"}, {"b", "a"}});
    EXPECT_EQ(toy.Solve(Algorithm::kAdaptive, negate), Status::FAILED) << "negate " << negate;
  }
}

}  // namespace
}  // namespace pushtamp::tamp
