#include "engine/distributed/group.h"

#include <cstdlib>
#include <string>

#include <gtest/gtest.h>

namespace pushtamp::distributed {
namespace {

// run plainly (ctest), the world is this process alone
TEST(Group, APlainProcessIsAGroupOfOne) {
  ASSERT_FALSE(LaunchedByMpirun()) << "this test is for a plain run";
  const Group& g = Group::World();
  EXPECT_FALSE(g.launched_by_mpirun());
  EXPECT_EQ(g.rank(), 0);
  EXPECT_EQ(g.size(), 1);
  EXPECT_TRUE(g.is_root());
  EXPECT_EQ(g.GatherToRoot("abc"), std::vector<std::string>{"abc"});
  EXPECT_TRUE(g.AllOk(true));
  EXPECT_FALSE(g.AllOk(false));
  EXPECT_EQ(g.BroadcastFromRoot("x"), "x");
}

// run by ctest under `mpirun -np 2` (tests/distributed/CMakeLists.txt); run plainly it fails, so
// it cannot pass without mpi having run it
TEST(Group, RanksGatherInRankOrder) {
  ASSERT_TRUE(LaunchedByMpirun()) << "run this test under mpirun -np 2 (ctest does: DistributedMpirun)";
  const Group& g = Group::World();
  ASSERT_TRUE(g.launched_by_mpirun());
  ASSERT_EQ(g.size(), 2);
  // texts of different lengths, one of them empty
  const std::string mine = g.rank() == 0 ? "rank zero" : "";
  const std::vector<std::string> all = g.GatherToRoot(mine);
  if (g.is_root()) {
    EXPECT_EQ(all, (std::vector<std::string>{"rank zero", ""}));
  } else {
    EXPECT_TRUE(all.empty());
  }
  // a failure on one rank is every rank's failure
  EXPECT_TRUE(g.AllOk(true));
  EXPECT_FALSE(g.AllOk(g.rank() != 1));
  EXPECT_EQ(g.BroadcastFromRoot(g.is_root() ? "from root" : "ignored"), "from root");
}

}  // namespace
}  // namespace pushtamp::distributed
