#include "core/geometry/pose2.h"

#include <numbers>

#include <gtest/gtest.h>

namespace semap {
namespace {

TEST(Pose2, ComposingWithTheInverseIsTheIdentity) {
  const Pose2 a{1.5, -2.0, 2.8};
  const Pose2 identity = a * a.Inverse();
  EXPECT_NEAR(identity.x, 0.0, 1e-12);
  EXPECT_NEAR(identity.y, 0.0, 1e-12);
  EXPECT_NEAR(identity.theta, 0.0, 1e-12);
}

TEST(Pose2, TransformsPointsByRotatingThenTranslating) {
  const Pose2 quarter_turn{1.0, 2.0, std::numbers::pi / 2};
  const Eigen::Vector2d p = quarter_turn * Eigen::Vector2d(1.0, 0.0);
  EXPECT_NEAR(p.x(), 1.0, 1e-12);
  EXPECT_NEAR(p.y(), 3.0, 1e-12);
}

TEST(Pose2, CompositionAgreesWithTransformingTwice) {
  const Pose2 a{0.3, -1.0, 0.7}, b{2.0, 0.5, -2.2};
  const Eigen::Vector2d q(0.4, -0.9);
  const Eigen::Vector2d once = (a * b) * q, twice = a * (b * q);
  EXPECT_NEAR(once.x(), twice.x(), 1e-12);
  EXPECT_NEAR(once.y(), twice.y(), 1e-12);
}

TEST(Pose2, NormalisesAnglesIntoTheHalfOpenInterval) {
  EXPECT_NEAR(NormaliseAngle(3 * std::numbers::pi), std::numbers::pi, 1e-12);
  EXPECT_NEAR(NormaliseAngle(-std::numbers::pi), std::numbers::pi, 1e-12);
  EXPECT_NEAR(NormaliseAngle(-5.0), -5.0 + 2 * std::numbers::pi, 1e-12);
  EXPECT_NEAR(NormaliseAngle(0.25), 0.25, 1e-12);
}

}  // namespace
}  // namespace semap
