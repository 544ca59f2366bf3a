// Objects in the map API's terms: where a camera saw a thing stand reaches ListObjects,
// WhereIs and GetObject; a thing only the laser saw says nothing of it.

#include "server/object_conversions.h"

#include <gtest/gtest.h>

namespace semap::server {
namespace {

ObjectSighting SightingAt(const Standing& standing) {
  ObjectSighting s;
  s.object = 7;
  s.position = {1.5, 2.0};
  s.seen_at = 100.0;
  s.standing = standing;
  return s;
}

TEST(ObjectConversions, AThingOnATableSaysSoAndAThingTheLaserSawSaysNothing) {
  LearnedObject mug;
  mug.id = 7;
  mug.last = SightingAt({true, 0.78f, 0.9f, Support::kSurface, 0.76f});
  const v1::ObjectSummary summary = ToSummary(mug);
  ASSERT_TRUE(summary.has_last_standing());
  EXPECT_EQ(summary.last_standing().support(), v1::Standing::SUPPORT_SURFACE);
  EXPECT_NEAR(summary.last_standing().support_height(), 0.76, 1e-6);
  EXPECT_NEAR(summary.last_standing().bottom(), 0.78, 1e-6);
  EXPECT_NEAR(summary.last_standing().top(), 0.9, 1e-6);
  const v1::Sighting sighting = ToProto(*mug.last);
  ASSERT_TRUE(sighting.has_standing());
  EXPECT_EQ(sighting.standing().support(), v1::Standing::SUPPORT_SURFACE);

  LearnedObject chair;
  chair.id = 8;
  chair.last = SightingAt({});
  EXPECT_FALSE(ToSummary(chair).has_last_standing());
  EXPECT_FALSE(ToProto(*chair.last).has_standing());
  LearnedObject on_floor;
  on_floor.last = SightingAt({true, 0.0f, 0.45f, Support::kFloor, 0.0f});
  EXPECT_EQ(ToSummary(on_floor).last_standing().support(), v1::Standing::SUPPORT_FLOOR);
}

}  // namespace
}  // namespace semap::server
