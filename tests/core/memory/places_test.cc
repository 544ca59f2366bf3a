// Usual places: sightings grouped within a radius, and a confidence that falls with time.

#include "core/memory/places.h"

#include <gtest/gtest.h>

namespace semap {
namespace {

TEST(Places, SightingsWithinTheRadiusGroupIntoOnePlaceAtTheirMean) {
  PlaceOptions options;
  std::vector<UsualPlace> places;
  AddToPlaces(places, {1.0, 1.0}, 10, options);
  AddToPlaces(places, {1.2, 1.0}, 20, options);
  AddToPlaces(places, {4.0, 1.0}, 30, options);
  ASSERT_EQ(places.size(), 2u);
  EXPECT_EQ(places[0].count, 2u);
  EXPECT_NEAR(places[0].position.x(), 1.1, 1e-9);
  EXPECT_DOUBLE_EQ(places[0].last_seen, 20);
  EXPECT_EQ(places[1].count, 1u);
}

TEST(Places, TheLeastSeenPlaceGoesWhenThereAreTooMany) {
  PlaceOptions options;
  options.max_places = 2;
  std::vector<UsualPlace> places;
  AddToPlaces(places, {0, 0}, 1, options);
  AddToPlaces(places, {0, 0.1}, 2, options);
  AddToPlaces(places, {5, 0}, 3, options);
  AddToPlaces(places, {10, 0}, 4, options);
  ASSERT_EQ(places.size(), 2u);
  EXPECT_EQ(places[0].count, 2u);
  EXPECT_EQ(places[1].position, Eigen::Vector2d(10, 0)) << "of two places seen once, the older went";
}

TEST(Places, MergingTwoObjectsPlacesAddsTheirCounts) {
  PlaceOptions options;
  std::vector<UsualPlace> a{{{0, 0}, 3, 10}}, b{{{0.2, 0}, 1, 20}, {{7, 7}, 2, 5}};
  MergePlaces(a, b, options);
  ASSERT_EQ(a.size(), 2u);
  EXPECT_EQ(a[0].count, 4u);
  EXPECT_DOUBLE_EQ(a[0].last_seen, 20);
}

TEST(Places, ConfidenceHalvesEveryHalfLifeAndScalesWithTheShare) {
  PlaceOptions options;
  EXPECT_DOUBLE_EQ(PlaceConfidence(1.0, 100, 100, options), 1.0);
  EXPECT_NEAR(PlaceConfidence(1.0, 0, options.half_life_s, options), 0.5, 1e-12);
  EXPECT_NEAR(PlaceConfidence(0.5, 0, 2 * options.half_life_s, options), 0.125, 1e-12);
  EXPECT_LT(PlaceConfidence(1.0, 0, 10, options), PlaceConfidence(1.0, 5, 10, options));
}

}  // namespace
}  // namespace semap
