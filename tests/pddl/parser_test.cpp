// parser tests: valid files parse into the expected model; each malformed file fails with a
// precise file:line:column and the right complaint.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "engine/pddl/parser.h"
#include "engine/pddl/planner.h"
#include "tests/pddl/benchmark_path.h"

namespace pushtamp::pddl {
namespace {

namespace fs = std::filesystem;

fs::path Malformed(const std::string& name) { return fs::path(PUSHTAMP_TEST_DATA_DIR) / "malformed" / name; }
fs::path Benchmarks() { return testing_support::IpcDir(); }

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
  PUSHTAMP_NEEDS_IPC();
  // depot's problems say (:domain Depot) for (domain depot)
  Domain d = ParseDomainFile(Benchmarks() / "depot" / "domain.pddl");
  Problem p = ParseProblemFile(Benchmarks() / "depot" / "p01.pddl", d);
  EXPECT_EQ(p.domain_name, "depot");
}

TEST(PddlParser, DerivedPredicatesAndQuantifiers) {
  PUSHTAMP_NEEDS_IPC();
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
  PUSHTAMP_NEEDS_IPC();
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
  PUSHTAMP_NEEDS_IPC();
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

// tokens as the grammar defines them: a name is letters, digits, '-' and '_', so '?' starts a
// variable and ';' a comment wherever they stand (fast downward and val read it so)
fs::path Tokens(const std::string& name) { return fs::path(PUSHTAMP_TEST_DATA_DIR) / "tokens" / name; }

TEST(PddlTokens, QuestionMarkAfterANameStartsAVariable) {
  // "(aircraft?a)": the predicate aircraft of ?a, not an unknown predicate 'aircraft?a'
  const Domain d = ParseDomainFile(Tokens("airport-glued-domain.pddl"));
  ASSERT_EQ(d.actions.size(), 1u);
  const Condition& pre = d.actions[0].precondition;
  ASSERT_EQ(pre.kind, Condition::Kind::kAnd);
  ASSERT_EQ(pre.children.size(), 4u);
  EXPECT_EQ(pre.children[0].atom.predicate, "aircraft");
  EXPECT_EQ(pre.children[0].atom.args, std::vector<std::string>{"?a"});
  EXPECT_EQ(pre.children[1].atom.predicate, "place");
  EXPECT_EQ(pre.children[1].atom.args, std::vector<std::string>{"?from"});
}

TEST(PddlTokens, VariablesBackToBackAreTwoVariables) {
  // ":parameters(?a?from ?to)" and "(at?a?from)"
  const Domain d = ParseDomainFile(Tokens("airport-glued-domain.pddl"));
  const Action& move = d.actions[0];
  ASSERT_EQ(move.parameters.size(), 3u);
  EXPECT_EQ(move.parameters[0].name, "?a");
  EXPECT_EQ(move.parameters[1].name, "?from");
  EXPECT_EQ(move.parameters[2].name, "?to");
  EXPECT_EQ(move.precondition.children[3].atom.predicate, "at");
  EXPECT_EQ(move.precondition.children[3].atom.args, (std::vector<std::string>{"?a", "?from"}));
  ASSERT_EQ(move.effect.children.size(), 3u);
  EXPECT_EQ(move.effect.children[0].atom.args, (std::vector<std::string>{"?a", "?to"}));
}

TEST(PddlTokens, GluedTaskSolvesLikeASpacedOne) {
  // the problem glues a quantified variable too: "(at?x p2)"
  const Domain d = ParseDomainFile(Tokens("airport-glued-domain.pddl"));
  const Problem p = ParseProblemFile(Tokens("airport-glued-problem.pddl"), d);
  ASSERT_EQ(p.goal.kind, Condition::Kind::kExists);
  Task t;
  const PlanResult r = Solve(d, p, SearchOptionsByName("astar"), &t);
  ASSERT_TRUE(r.solved());
  EXPECT_EQ(r.steps, std::vector<std::string>{"(move a1 p1 p2)"});
}

TEST(PddlTokens, SemicolonStartsACommentAnywhere) {
  // after a name, after ')' and after a variable, with no space before it
  const Domain d = ParseDomainFile(Tokens("comment-glued-domain.pddl"));
  EXPECT_EQ(d.name, "comment-glued");
  ASSERT_EQ(d.predicates.size(), 2u);
  EXPECT_EQ(d.predicates[1].name, "off");
  ASSERT_EQ(d.predicates[1].parameters.size(), 1u);
  EXPECT_EQ(d.predicates[1].parameters[0].name, "?x");
  ASSERT_EQ(d.actions.size(), 1u);
  EXPECT_EQ(d.actions[0].name, "flip");
}

TEST(PddlTokens, ErrorsNameTheNameWithoutTheGluedVariable) {
  // "(holding?x)" with no predicate holding: the message names 'holding' at its own column
  const fs::path path = Tokens("unknown-glued-domain.pddl");
  try {
    ParseDomainFile(path);
    FAIL() << "parsed without error";
  } catch (const ParseError& e) {
    EXPECT_NE(std::string(e.what()).find("unknown predicate 'holding'"), std::string::npos) << e.what();
    EXPECT_EQ(e.line(), 6);
    EXPECT_EQ(e.column(), 20);
  }
}

TEST(PddlTokens, QuestionMarkAloneIsNotAVariable) {
  // "??y" is '?' then '?y': the lone '?' has no name
  const fs::path path = Tokens("lone-question-mark-domain.pddl");
  try {
    ParseDomainFile(path);
    FAIL() << "parsed without error";
  } catch (const ParseError& e) {
    EXPECT_NE(std::string(e.what()).find("expected a variable name after '?'"), std::string::npos) << e.what();
    EXPECT_EQ(e.line(), 5);
    EXPECT_EQ(e.column(), 21);
  }
}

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
