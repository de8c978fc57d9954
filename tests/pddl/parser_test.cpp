// parser tests: valid files parse into the expected model; each malformed file fails with a
// precise file:line:column and the right complaint.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "engine/pddl/parser.h"

namespace pushtamp::pddl {
namespace {

namespace fs = std::filesystem;

fs::path Malformed(const std::string& name) { return fs::path(PUSHTAMP_TEST_DATA_DIR) / "malformed" / name; }
fs::path Benchmarks() { return fs::path(PUSHTAMP_SHARED_DIR) / "pddl-benchmarks"; }

TEST(PddlParser, BaseDomainAndProblemParse) {
  Domain d = ParseDomainFile(Malformed("base-domain.pddl"));
  EXPECT_EQ(d.name, "base");
  ASSERT_EQ(d.predicates.size(), 4u);
  EXPECT_EQ(d.predicates[0].name, "on");
  EXPECT_EQ(d.predicates[0].parameters[1].types, std::vector<std::string>{"block"});
  ASSERT_EQ(d.constants.size(), 1u);
  EXPECT_EQ(d.constants[0].name, "table");
  ASSERT_EQ(d.actions.size(), 1u);
  const Action& pick = d.actions[0];
  EXPECT_EQ(pick.parameters.size(), 3u);
  EXPECT_EQ(pick.precondition.kind, Condition::Kind::kAnd);
  EXPECT_EQ(pick.precondition.children.size(), 3u);
  ASSERT_EQ(pick.effect.children.size(), 5u);
  EXPECT_EQ(pick.effect.children[2].kind, Effect::Kind::kDelete);
  EXPECT_EQ(pick.effect.children[4].kind, Effect::Kind::kIncreaseCost);
  EXPECT_DOUBLE_EQ(pick.effect.children[4].cost.number, 1.0);
  EXPECT_EQ(pick.where.line, 9);

  Problem p = ParseProblemFile(Malformed("base-problem.pddl"), d);
  EXPECT_EQ(p.objects.size(), 3u);
  EXPECT_EQ(p.init.size(), 4u);
  EXPECT_EQ(p.init[1].args, (std::vector<std::string>{"b", "table"}));
  EXPECT_TRUE(p.minimize_total_cost);
  EXPECT_EQ(p.goal.kind, Condition::Kind::kAtom);
}

TEST(PddlParser, NamesAreCaseInsensitive) {
  // depot's problems say (:domain Depot) for (domain depot)
  Domain d = ParseDomainFile(Benchmarks() / "depot" / "domain.pddl");
  Problem p = ParseProblemFile(Benchmarks() / "depot" / "p01.pddl", d);
  EXPECT_EQ(p.domain_name, "depot");
}

TEST(PddlParser, DerivedPredicatesAndQuantifiers) {
  Domain d = ParseDomainFile(Benchmarks() / "psr-middle" / "domain.pddl");
  ASSERT_EQ(d.derived.size(), 4u);
  EXPECT_EQ(d.derived[0].predicate, "upstream");
  EXPECT_EQ(d.derived[0].parameters.size(), 4u);
  EXPECT_EQ(d.types.count("device"), 1u);
  const Action& wait = d.actions[2];
  EXPECT_EQ(wait.name, "wait");
  EXPECT_EQ(wait.precondition.kind, Condition::Kind::kExists);
  EXPECT_EQ(wait.effect.kind, Effect::Kind::kForall);
  EXPECT_EQ(wait.effect.children[0].kind, Effect::Kind::kWhen);
}

TEST(PddlParser, EveryBenchmarkFileParses) {
  int problems = 0;
  for (const auto& dir : fs::directory_iterator(Benchmarks())) {
    if (!dir.is_directory()) continue;
    Domain d = ParseDomainFile(dir.path() / "domain.pddl");
    for (const auto& f : fs::directory_iterator(dir.path())) {
      std::string name = f.path().filename().string();
      if (name.find("domain") != std::string::npos) continue;
      EXPECT_NO_THROW(ParseProblemFile(f.path(), d)) << f.path();
      ++problems;
    }
  }
  EXPECT_GT(problems, 300);
}

TEST(PddlParser, OriginalMiconicDomainIsRejectedPrecisely) {
  // orig-domain.pddl uses predicates as types ("?p - conflict_a"), which pddl does not allow
  try {
    ParseDomainFile(Benchmarks() / "miconic-fulladl" / "orig-domain.pddl");
    FAIL() << "expected an error";
  } catch (const ParseError& e) {
    EXPECT_NE(std::string(e.what()).find("undefined type 'conflict_a'"), std::string::npos) << e.what();
    EXPECT_EQ(e.line(), 51);
  }
}

struct MalformedCase {
  std::string file;
  bool is_problem;
  int line, column;
  std::string message;
};

class PddlMalformed : public ::testing::TestWithParam<MalformedCase> {};

TEST_P(PddlMalformed, ReportsFileLineColumnAndCause) {
  const MalformedCase& c = GetParam();
  fs::path path = Malformed(c.file);
  try {
    if (c.is_problem) {
      Domain d = ParseDomainFile(Malformed("base-domain.pddl"));
      ParseProblemFile(path, d);
    } else {
      ParseDomainFile(path);
    }
    FAIL() << c.file << " parsed without error";
  } catch (const ParseError& e) {
    std::string prefix = path.string() + ":" + std::to_string(c.line) + ":" + std::to_string(c.column) + ": ";
    std::string what = e.what();
    EXPECT_EQ(what.substr(0, prefix.size()), prefix) << what;
    EXPECT_NE(what.find(c.message), std::string::npos) << what;
    EXPECT_EQ(e.line(), c.line);
    EXPECT_EQ(e.column(), c.column);
  }
}

INSTANTIATE_TEST_SUITE_P(
    Files, PddlMalformed,
    ::testing::Values(
        MalformedCase{"d01-missing-close.pddl", false, 7, 1, "the '(' opened at 1:1 is never closed"},
        MalformedCase{"d02-extra-close.pddl", false, 7, 1, "unexpected ')'"},
        MalformedCase{"d03-unknown-predicate.pddl", false, 5, 36, "unknown predicate 'holding'"},
        MalformedCase{"d04-wrong-arity.pddl", false, 5, 19, "predicate 'on' takes 2 arguments, found 1"},
        MalformedCase{"d05-undefined-type.pddl", false, 6, 23, "undefined type 'blok'"},
        MalformedCase{"d06-bad-requirement.pddl", false, 2, 26, "unknown requirement ':teleportation'"},
        MalformedCase{"d07-truncated.pddl", false, 6, 1, "unexpected end of file: the '(' opened at 5:19"},
        MalformedCase{"d08-unsupported-requirement.pddl", false, 2, 26, "':durative-actions' is not supported"},
        MalformedCase{"d09-unknown-section.pddl", false, 3, 4, "unknown domain section ':axioms'"},
        MalformedCase{"d10-undefined-variable.pddl", false, 5, 26, "undefined variable '?y'"},
        MalformedCase{"d11-duplicate-action.pddl", false, 4, 12, "duplicate action 'touch'"},
        MalformedCase{"d12-missing-question-mark.pddl", false, 4, 18, "expected a variable '?name', found 'x'"},
        MalformedCase{"d13-derived-in-effect.pddl", false, 7, 36, "derived predicate 'safe' cannot be an action effect"},
        MalformedCase{"d14-not-two-arguments.pddl", false, 5, 35, "'not' takes exactly one condition"},
        MalformedCase{"d15-bad-character.pddl", false, 2, 31, "unexpected character '\\xc3'"},
        MalformedCase{"d16-dash-without-type.pddl", false, 3, 18, "expected a type after '-', found ')'"},
        MalformedCase{"d17-or-in-effect.pddl", false, 5, 14, "'or' is not allowed in an effect"},
        MalformedCase{"d18-empty.pddl", false, 1, 1, "expected '(define ...)', found end of file"},
        MalformedCase{"d19-increase-other-function.pddl", false, 7, 45, "only (increase (total-cost) ...) is supported"},
        MalformedCase{"d20-action-missing-name.pddl", false, 3, 12, "expected the action name, found ':parameters'"},
        MalformedCase{"d21-unstratified.pddl", false, 4, 43, "'odd' depends on itself through a negation"},
        MalformedCase{"p01-unknown-object.pddl", true, 4, 16, "unknown object or constant 'zz'"},
        MalformedCase{"p02-wrong-domain.pddl", true, 2, 12, "problem is for domain 'blocksworld', but the domain is 'base'"},
        MalformedCase{"p03-missing-goal.pddl", true, 4, 19, "expected a '(:goal ...)' section"},
        MalformedCase{"p04-object-type-mismatch.pddl", true, 4, 16, "object 'a' has type block, but the parameter needs hand"},
        MalformedCase{"p05-undefined-object-type.pddl", true, 3, 17, "undefined type 'blok'"},
        MalformedCase{"p06-negative-init.pddl", true, 4, 19, "negative literals are not allowed in :init"},
        MalformedCase{"p07-bad-metric.pddl", true, 6, 12, "expected 'minimize', found 'maximize'"},
        MalformedCase{"p08-variable-in-init.pddl", true, 4, 26, "variables are not allowed in :init"},
        MalformedCase{"p09-domain-as-problem.pddl", true, 1, 10, "expected a problem, found a domain definition"},
        MalformedCase{"p10-goal-wrong-arity.pddl", true, 5, 29, "predicate 'clear' takes 1 argument, found 2"},
        MalformedCase{"p11-duplicate-object.pddl", true, 3, 17, "duplicate object 'a'"}),
    [](const ::testing::TestParamInfo<MalformedCase>& info) {
      std::string n = info.param.file.substr(0, info.param.file.find('.'));
      for (char& ch : n)
        if (ch == '-') ch = '_';
      return n;
    });

TEST(PddlParser, ProblemBuiltInMemoryIsChecked) {
  Domain d = ParseDomainFile(Malformed("base-domain.pddl"));
  Problem p;
  p.name = "mem";
  p.AddObject("a", "block");
  p.AddObject("h", "hand");
  p.AddInit("free", {"h"});
  p.goal = Condition::MakeAtom("holding", {"h", "a"});
  EXPECT_NO_THROW(CheckProblem(d, p));
  p.AddInit("clear", {"zz"});
  try {
    CheckProblem(d, p);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("unknown object 'zz' in (clear zz)"), std::string::npos) << e.what();
  }
  p.init.pop_back();
  p.AddInit("free", {"a"});  // a is a block, free takes a hand
  EXPECT_THROW(CheckProblem(d, p), Error);
}

}  // namespace
}  // namespace pushtamp::pddl
