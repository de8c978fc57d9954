#include "engine/tamp/stream.h"

#include <gtest/gtest.h>

#include "engine/common/assets.h"
#include "engine/common/error.h"
#include "engine/pddl/parser.h"

namespace pushtamp::tamp {
namespace {

TEST(Streams, TheBinPickingStreamFileParsesAndFitsItsDomain) {
  const StreamFile f = ParseStreamFile(AssetPath("pddl/bin_picking/stream.pddl"));
  const pddl::Domain d = pddl::ParseDomainFile(AssetPath("pddl/bin_picking/domain.pddl"));
  EXPECT_NO_THROW(CheckStreams(f, d));
  ASSERT_EQ(f.streams.size(), 8u);
  EXPECT_EQ(f.streams[0].name, "sample-pose");
  EXPECT_EQ(f.streams[0].inputs, (std::vector<std::string>{"?b", "?r"}));
  EXPECT_EQ(f.streams[0].outputs, (std::vector<std::string>{"?p"}));
  EXPECT_EQ(f.streams[0].certified.size(), 2u);
  EXPECT_TRUE(f.streams[5].is_test());
  ASSERT_EQ(f.functions.size(), 1u);
  EXPECT_EQ(f.functions[0].name, "distance");
}

TEST(Streams, MalformedStreamFilesNameTheLine) {
  const char* cases[] = {
      "(define (stream s) (:stream a :inputs (?x) :domain (P ?x) :certified (Q ?x)",    // not closed
      "(define (stream s) (:stream a :inputs (?x) :domain (P ?y) :certified (Q ?x)))",  // ?y not an input
      "(define (stream s) (:stream a :inputs (?x) :domain (P ?x) :outputs (?x) :certified (Q ?x)))",
      "(define (stream s) (:stream a :inputs (?x) :domain (P ?x)))",                   // no :certified
      "(define (stream s) (:stream a :inputs (?x) :domain (P ?x) :bogus () :certified (Q ?x)))",
      "(define (stream s)\n (:stream a :inputs (x) :domain (P x) :certified (Q x)))",    // no '?'
      "(define (stream s) (:stream a :inputs (?x) :domain (P ?x) :certified (Q ?x ?z)))",
      "(define (stream s) (:gadget a))",
      "",
  };
  for (const char* text : cases) {
    try {
      ParseStreams(text, "bad.pddl");
      ADD_FAILURE() << "accepted: " << text;
    } catch (const pddl::ParseError& e) {
      EXPECT_EQ(e.file(), "bad.pddl");
      EXPECT_GE(e.line(), 1) << e.what();
      EXPECT_NE(std::string(e.what()).find("bad.pddl:"), std::string::npos) << e.what();
    }
  }
}

TEST(Streams, APredicateTheDomainLacksOrAStreamWithoutImplementationIsAClearError) {
  const pddl::Domain d = pddl::ParseDomainFile(AssetPath("pddl/bin_picking/domain.pddl"));
  const StreamFile unknown = ParseStreams(
      "(define (stream s)\n (:stream sample-pose :inputs (?b) :domain (Block ?b) :outputs (?p)\n :certified (Nowhere ?b ?p)))",
      "s.pddl");
  try {
    CheckStreams(unknown, d);
    ADD_FAILURE();
  } catch (const pddl::ParseError& e) {
    EXPECT_EQ(e.line(), 3);
    EXPECT_NE(std::string(e.what()).find("nowhere"), std::string::npos) << e.what();
  }
  const StreamFile f = ParseStreamFile(AssetPath("pddl/bin_picking/stream.pddl"));
  StreamRegistry partial;
  partial["sample-pose"] = {[](const std::vector<ValuePtr>&) { return TestGenerator([] { return true; }); }, 0};
  try {
    CheckBindings(f, partial);
    ADD_FAILURE();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("'sample-grasp' has no implementation"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("stream.pddl"), std::string::npos) << e.what();
  }
}

TEST(Streams, GeneratorsAreFiniteAndSayWhenExhausted) {
  auto list = ListGenerator({{}, {}, {}}, 2);
  EXPECT_EQ(list->Next().size(), 2u);
  EXPECT_FALSE(list->exhausted());
  EXPECT_EQ(list->Next().size(), 1u);
  EXPECT_TRUE(list->exhausted());
  auto test = TestGenerator([] { return false; });
  EXPECT_TRUE(test->Next().empty());
  EXPECT_TRUE(test->exhausted());
}

TEST(Streams, AFallbackRunsItsCostlyCallOnlyWhenTheCheapOneGaveNothing) {
  int costly_calls = 0;
  auto costly = [&]() -> std::vector<std::vector<ValuePtr>> {
    ++costly_calls;
    return {{}};
  };
  auto hit = FallbackGenerator([]() -> std::vector<std::vector<ValuePtr>> { return {{}}; }, costly);
  EXPECT_EQ(hit->Next().size(), 1u);
  EXPECT_TRUE(hit->exhausted());
  EXPECT_FALSE(hit->deferred());
  EXPECT_EQ(costly_calls, 0);

  auto miss = FallbackGenerator([]() -> std::vector<std::vector<ValuePtr>> { return {}; }, costly);
  EXPECT_TRUE(miss->Next().empty());
  EXPECT_FALSE(miss->exhausted());  // not a verdict yet: the costly try is still to come
  EXPECT_TRUE(miss->deferred());
  EXPECT_EQ(miss->Next().size(), 1u);
  EXPECT_TRUE(miss->exhausted());
  EXPECT_EQ(costly_calls, 1);
}

}  // namespace
}  // namespace pushtamp::tamp
