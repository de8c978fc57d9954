#include "engine/tamp/stream.h"

#include <gtest/gtest.h>

#include "engine/common/assets.h"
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

}  // namespace
}  // namespace pushtamp::tamp
