// Cutting views of people side by side between their heads, on shapes built by hand.

#include "core/rgbd/people_split.h"

#include <gtest/gtest.h>

namespace semap {
namespace {

const Eigen::Vector3f kUp = Eigen::Vector3f::UnitZ();
const Eigen::Vector4f kFloor(0, 0, 1, 0);

// A standing body seen from the front (the plane x = 2): shoulders `shoulders` wide up
// to 1.45 m, a head 0.2 m wide up to 1.75 m, centred at y.
void AddBody(ColouredCloud& cloud, float y, float shoulders = 0.45f) {
  for (float z = 0.0f; z <= 1.75f; z += 0.02f) {
    const float half = z <= 1.45f ? shoulders / 2 : 0.1f;
    for (float dy = -half; dy <= half; dy += 0.02f) cloud.push_back({Eigen::Vector3f(2.0f, y + dy, z), {}});
  }
}

TEST(PeopleSplit, TwoTouchingPeopleAreCutBetweenTheirHeads) {
  ColouredCloud two;
  AddBody(two, 0.0f);
  AddBody(two, 0.45f);  // shoulder to shoulder
  const std::vector<ColouredCloud> parts = SplitAtHeads(two, kUp, kFloor, PeopleSplitOptions{});
  ASSERT_EQ(parts.size(), 2u);
  for (const ColouredCloud& part : parts) {
    float low = 1e9f, high = -1e9f;
    for (const ColouredPoint& p : part) {
      low = std::min(low, p.position.y());
      high = std::max(high, p.position.y());
    }
    EXPECT_LT(high - low, 0.5f);  // one body each
  }
}

TEST(PeopleSplit, AFlatToppedThingAndOnePersonStayWhole) {
  ColouredCloud shelf;  // 1 m wide, 1.6 m tall, flat on top
  for (float z = 0.0f; z <= 1.6f; z += 0.02f) {
    for (float y = 0.0f; y <= 1.0f; y += 0.02f) shelf.push_back({Eigen::Vector3f(2.0f, y, z), {}});
  }
  EXPECT_EQ(SplitAtHeads(shelf, kUp, kFloor, PeopleSplitOptions{}).size(), 1u);
  ColouredCloud one;
  AddBody(one, 0.0f, 0.6f);  // broad, but a single head
  EXPECT_EQ(SplitAtHeads(one, kUp, kFloor, PeopleSplitOptions{}).size(), 1u);
}

}  // namespace
}  // namespace semap
