#include "cli/sweep/grid.hpp"

#include <gtest/gtest.h>

namespace dyson::cli::sweep {
namespace {

using Values = std::vector<std::string>;

TEST(SweepGrid, ListsAndRanges) {
  EXPECT_EQ(parse_grid("learn.k1_max=0.15,0.17,1e-3").values, (Values{"0.15", "0.17", "1e-3"}));
  EXPECT_EQ(parse_grid("learn.seed=1:5:1").values, (Values{"1", "2", "3", "4", "5"}));
  // As many decimals as FROM and STEP have; TO reached despite rounding (0.15 + 4 * 0.01).
  EXPECT_EQ(parse_grid("k=0.15:0.19:0.01").values,
            (Values{"0.15", "0.16", "0.17", "0.18", "0.19"}));
  EXPECT_EQ(parse_grid("k=0:1:0.1").values.size(), 11u);
  EXPECT_EQ(parse_grid("k=1:0:-0.5").values, (Values{"1.0", "0.5", "0.0"}));
  EXPECT_EQ(parse_grid("k=-0.2:0.2:0.1").values, (Values{"-0.2", "-0.1", "0.0", "0.1", "0.2"}));
  EXPECT_EQ(parse_grid("k=3:3:1").values, (Values{"3"}));
  EXPECT_EQ(parse_grid("k=1e-3:3e-3:1e-3").values.size(), 3u);
  EXPECT_EQ(parse_grid("gains[2]=1,2").name, "gains[2]");
}

TEST(SweepGrid, RefusesWhatIsNotAGrid) {
  for (const char* text :
       {"k", "=1,2", "k=", "k=1,,2", "k=a,b", "k=1:2", "k=1:2:0", "k=1:2:-1", "k=1:x:1",
        "k=0:1e9:1", "k=nan,1", "k=inf:1:1", "k;rm=1", "k\n=1", "a b=1"}) {
    EXPECT_THROW(parse_grid(text), GridError) << text;
  }
  try {
    parse_grid("learn.k1=0.1:0.2:-0.1");
    FAIL();
  } catch (const GridError& e) {
    EXPECT_STREQ(e.what(), "--grid learn.k1: STEP -0.1 does not lead from 0.1 to 0.2");
  }
}

TEST(SweepGrid, CellsAreNumberedWithTheLastGridFastest) {
  const Cells cells({parse_grid("a=1,2"), parse_grid("b=10:30:10")});
  ASSERT_EQ(cells.count(), 6u);
  EXPECT_EQ(cells.values(1), (Values{"1", "10"}));
  EXPECT_EQ(cells.values(3), (Values{"1", "30"}));
  EXPECT_EQ(cells.values(4), (Values{"2", "10"}));
  EXPECT_EQ(cells.values(6), (Values{"2", "30"}));
}

TEST(SweepGrid, CellsRefuseDuplicatesAndHugeProducts) {
  EXPECT_THROW(Cells({parse_grid("a=1,2"), parse_grid("a=3")}), GridError);
  EXPECT_THROW(Cells({parse_grid("a=1:1000:1"), parse_grid("b=1:1000:1"), parse_grid("c=1,2")}),
               GridError);
  EXPECT_EQ(Cells({parse_grid("a=1:1000:1"), parse_grid("b=1:1000:1")}).count(), 1'000'000u);
}

}  // namespace
}  // namespace dyson::cli::sweep
