// Wall filter: points at known distances from an axis-aligned room's walls,
// for the paper-literal symmetric band, the paper band whose side beyond the
// walls follows the contiguous run of depths, and the robust asymmetric one.
#include "thermo/core/wall_filter.h"

#include <gtest/gtest.h>

#include <algorithm>

#include "axis_room_walls.h"

namespace thermo::core {
namespace {

struct Case {
  Eigen::Vector3f p;
  bool literal_keeps;  // kPaperLiteral: ±0.10 m
  bool paper_keeps;    // kPaper: 0.10 m inside, the depth run beyond
  bool robust_keeps;
  int wall;
};

TEST(WallFilterTest, BandsSpanAndAssignment) {
  const std::vector<Case> cases = {
      {{2.98f, 0.0f, 0.0f}, true, true, true, 0},       // on +x, 2 cm inside
      {{2.93f, 0.0f, 0.0f}, true, true, false, 0},      // 7 cm inside: robust band is tighter
      {{3.08f, 0.0f, 0.0f}, true, true, true, 0},       // 8 cm beyond (recessed glass)
      {{3.25f, 0.0f, 0.0f}, false, true, true, 0},      // 25 cm beyond, still in the reveal
      {{6.0f, 0.0f, 0.0f}, false, false, false, -1},    // outdoors seen through a window
      {{0.5f, 2.49f, 0.5f}, true, true, true, 1},       // +y
      {{0.5f, 0.5f, 0.0f}, false, false, false, -1},    // clutter in the middle
      {{-1.99f, 0.0f, 1.8f}, false, false, false, -1},  // above the ceiling (1.7) + margin
      {{-1.99f, 0.0f, -1.0f}, true, true, true, 2},     // on −x
      {{0.0f, -1.52f, 0.0f}, true, true, true, 3},      // −y
      // Beyond the +y neighbour of +x, 0.8 m out: past an empty 0.55 m
      // stretch after the reveal's 0.25 m, so outside the paper's depth run.
      {{3.0f, 3.3f, 0.0f}, false, false, false, -1},
  };
  std::vector<Eigen::Vector3f> points;
  std::vector<std::uint32_t> candidates;
  // Many exact wall points so the robust spread estimate is tiny.
  for (int i = 0; i < 400; ++i) {
    points.emplace_back(3.0f, -1.0f + 0.005f * i, 0.0f);
    candidates.push_back(static_cast<std::uint32_t>(points.size() - 1));
  }
  const std::size_t first_case = points.size();
  for (const Case& c : cases) {
    points.push_back(c.p);
    candidates.push_back(static_cast<std::uint32_t>(points.size() - 1));
  }
  VerticalSpan span{true, -1.1, true, 1.7};
  for (const Variant variant : {Variant::kPaperLiteral, Variant::kPaper, Variant::kRobust}) {
    WallFilterOptions options;
    options.variant = variant;
    const WallFilterResult result =
        FilterWallPoints(points, candidates, testing::AxisRoomWalls(), span, options);
    for (std::size_t i = 0; i < cases.size(); ++i) {
      const std::uint32_t index = static_cast<std::uint32_t>(first_case + i);
      const auto it = std::find(result.indices.begin(), result.indices.end(), index);
      const bool kept = it != result.indices.end();
      const bool expected = variant == Variant::kPaperLiteral ? cases[i].literal_keeps
                            : variant == Variant::kPaper      ? cases[i].paper_keeps
                                                              : cases[i].robust_keeps;
      EXPECT_EQ(kept, expected) << "case " << i << " variant " << static_cast<int>(variant);
      if (kept) {
        EXPECT_EQ(result.wall[it - result.indices.begin()], cases[i].wall) << i;
      }
    }
    if (variant == Variant::kRobust) {
      EXPECT_DOUBLE_EQ(result.inside_distance_m, options.inside_min_m);  // noise-free walls
      EXPECT_DOUBLE_EQ(result.outside_distance_m, options.outside_distance_m);
    }
    EXPECT_GE(result.support[0], 400u);
  }
}

}  // namespace
}  // namespace thermo::core
