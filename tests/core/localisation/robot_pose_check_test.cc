// Checking the pose a robot gives from its own localiser against its scan (issue 29: robots
// that localise themselves), on the simulated house: mapped on day one from the true
// poses, checked on day two, with things moved and a person walking.

#include "core/localisation/robot_pose_check.h"

#include <cmath>
#include <iostream>
#include <numbers>

#include <gtest/gtest.h>

#include "core/localisation/localiser.h"
#include "core/mapping/static_map.h"
#include "robot-agent/sim/scenario.h"
#include "robot-agent/sim/truth_mapping.h"

namespace semap {
namespace {

constexpr double kDegree = std::numbers::pi / 180.0;
constexpr std::size_t kEveryFrame = 20;  // day two at 40 Hz: two frames a second

struct Verdicts {
  int frames = 0, agrees = 0, disagrees = 0, unconfirmed = 0;
  double worst_fit_error_m = 0.0;  // of a disagreeing verdict's scan_fits against the truth
  void Add(const RobotPoseVerdict& verdict, const Pose2& truth) {
    ++frames;
    agrees += verdict.agreement == RobotPoseAgreement::kAgrees;
    unconfirmed += verdict.agreement == RobotPoseAgreement::kUnconfirmed;
    if (verdict.agreement != RobotPoseAgreement::kDisagrees) return;
    ++disagrees;
    worst_fit_error_m = std::max(worst_fit_error_m, (verdict.scan_fits.translation() - truth.translation()).norm());
  }
  double Share(int count) const { return static_cast<double>(count) / frames; }
};

// The house of one seed: mapped on day one from the true poses; day two's frames.
struct House {
  explicit House(uint64_t seed) {
    auto runner = *sim::ScenarioRunner::Create(sim::HouseDays(seed, 2));
    day_two = sim::MapRunsFromTruth(*runner, 1, map);
    field.Update(map.grid());
  }
  StaticMap map{StaticMap::Options{}};
  DistanceField field{{.likelihood_sigma_m = Localiser::Options{}.likelihood_sigma_m}};
  std::vector<sim::SimFrame> day_two;
};

// Each sampled frame of day two, checked at its true pose moved by `offset` (in the
// robot's frame, so that "aside" is across the way it drives).
Verdicts Check(const House& house, const Pose2& offset, double sigma_m = 0.0) {
  const RobotPoseCheck check(RobotPoseCheck::Options{});
  Verdicts verdicts;
  for (std::size_t i = 0; i < house.day_two.size(); i += kEveryFrame) {
    const sim::SimFrame& f = house.day_two[i];
    const RobotMapPose given{f.truth.robot_pose * offset, sigma_m, 0.0};
    verdicts.Add(check.Check(*f.frame.scan, given, house.field), f.truth.robot_pose);
  }
  return verdicts;
}

void Print(const char* what, uint64_t seed, const Verdicts& v) {
  std::cout << what << ", seed " << seed << ": " << v.frames << " frames, agrees " << v.Share(v.agrees)
            << ", disagrees " << v.Share(v.disagrees) << ", unconfirmed " << v.Share(v.unconfirmed)
            << ", worst fit error " << v.worst_fit_error_m << " m\n";
}

// Seeds 1-5 when written (93 frames each): every true pose and every one 8 cm and 1.5
// degrees off agreed; at 0.5 m aside 98-100 % disagreed, the scan found within 0.09 m of
// the truth (the rest agreed: a corridor's length), turned 15 degrees 99-100 % did; 0.5 m
// aside with a stated sigma of 0.3 m all agreed.
TEST(RobotPoseCheck, ATruePoseAgreesAndOneHalfAMetreOffDoesNot) {
  for (uint64_t seed = 1; seed <= 5; ++seed) {
    const House house(seed);
    const Verdicts truth = Check(house, Pose2{});
    const Verdicts near = Check(house, Pose2{0.08, -0.05, 1.5 * kDegree});
    const Verdicts aside = Check(house, Pose2{0.0, 0.5, 0.0});
    const Verdicts turned = Check(house, Pose2{0.0, 0.0, 15 * kDegree});
    const Verdicts uncertain = Check(house, Pose2{0.0, 0.5, 0.0}, /*sigma_m=*/0.3);
    Print("true pose", seed, truth);
    Print("8 cm, 1.5 degrees off", seed, near);
    Print("0.5 m aside", seed, aside);
    Print("turned 15 degrees", seed, turned);
    Print("0.5 m aside, sigma 0.3 m", seed, uncertain);
    EXPECT_GE(truth.Share(truth.agrees), 0.95) << seed;
    EXPECT_GE(near.Share(near.agrees), 0.95) << seed;
    EXPECT_GE(aside.Share(aside.disagrees), 0.9) << seed;
    EXPECT_LE(aside.Share(aside.agrees), 0.05) << seed;
    EXPECT_LE(aside.worst_fit_error_m, 0.2) << seed;  // the scan is found where the robot is
    EXPECT_GE(turned.Share(turned.disagrees), 0.9) << seed;
    EXPECT_GE(uncertain.Share(uncertain.agrees), 0.9) << seed;  // three sigmas cover 0.5 m
  }
}

}  // namespace
}  // namespace semap
