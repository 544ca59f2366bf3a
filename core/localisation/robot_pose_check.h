#ifndef SEMAP_CORE_LOCALISATION_ROBOT_POSE_CHECK_H_
#define SEMAP_CORE_LOCALISATION_ROBOT_POSE_CHECK_H_

#include <vector>

#include <Eigen/Core>

#include "core/geometry/pose2.h"
#include "core/localisation/scan_matcher.h"
#include "core/mapping/distance_field.h"
#include "core/sensors/sensor_frame.h"

namespace semap {

// What a scan says of a pose the robot gave in the map frame (its own localiser's).
enum class RobotPoseAgreement {
  kUnchecked,    // nothing to check against (no scan, or the map is the session's own)
  kAgrees,       // the scan fits the map there, or within the tolerance
  kDisagrees,    // the scan fits the map clearly elsewhere
  kUnconfirmed,  // the scan fits the map neither there nor anywhere near
};

struct RobotPoseVerdict {
  RobotPoseAgreement agreement = RobotPoseAgreement::kUnchecked;
  // The mean likelihood of the scan's endpoints at the given pose, and at scan_fits.
  double score = 0.0;
  double fit_score = 0.0;
  // Where the scan fits the map best (kDisagrees), or the fit within the tolerance that
  // confirmed the pose, or the pose itself.
  Pose2 scan_fits;
};

// Checks a robot's own pose against its scan, as a planner checks a claim before acting on
// it: a robot whose localiser is lost, or whose map frame is not the site's, must not
// write its scans into the site's map at the wrong place. The scan is first scored where
// the robot says it is; only a scan that does not fit there is looked for nearby, by the
// scan matcher started from the pose and from a lattice of offsets around it (the
// matcher's basin is about its outlier distance wide). A pose off by more than about
// search_step_m plus that basin, or by a room, is kUnconfirmed rather than kDisagrees.
class RobotPoseCheck {
 public:
  struct Options {
    // A scan fits the map where the mean likelihood of its endpoints is at least this
    // (Localiser::Options::localised_score, the bar a localised session meets).
    double fits_score = 0.75;
    // Where the scan fits and the given pose may differ by the larger of these and
    // tolerance_sigmas of the pose's standard deviations: a localiser is a few centimetres
    // off as a rule, and a thing's place is asked to 0.3 m.
    double min_tolerance_m = 0.2;
    double min_tolerance_rad = 0.087;  // 5 degrees
    double tolerance_sigmas = 3.0;
    // ...and at most these, whatever sigmas the robot states: about how far the search
    // reaches, so that a robot claiming to know nothing is not taken as agreeing.
    double max_tolerance_m = 0.6;
    double max_tolerance_rad = 0.3;
    // The lattice of starts: the pose, and each combination of -1, 0, +1 steps in x, y and
    // theta, nearest first.
    double search_step_m = 0.3;
    double search_step_rad = 0.15;
    // The scan is thinned to one endpoint a cell of this side before matching.
    double voxel_m = 0.05;
    // The match's prior holds it loosely near its start, only so that a direction the
    // walls do not constrain (a corridor's length) stays put.
    double prior_sigma_m = 1.0;
    double prior_sigma_rad = 0.5;
    ScanMatcher::Options matcher;
  };

  explicit RobotPoseCheck(const Options& options) : options_(options), matcher_(options.matcher) {}

  // `field` keeps likelihoods (DistanceField::Options::likelihood_sigma_m > 0), as the
  // site's does for its localisers.
  RobotPoseVerdict Check(const LaserScan& scan, const RobotMapPose& pose, const DistanceField& field) const;

 private:
  double MeanLikelihood(const std::vector<Eigen::Vector2d>& robot_points, const Pose2& map_from_robot,
                        const DistanceField& field) const;
  // The offsets of the lattice of starts, the pose's own first.
  std::vector<Pose2> Starts(const Pose2& pose) const;
  bool WithinTolerance(const Pose2& a, const Pose2& b, const RobotMapPose& pose) const;

  Options options_;
  ScanMatcher matcher_;
};

}  // namespace semap

#endif  // SEMAP_CORE_LOCALISATION_ROBOT_POSE_CHECK_H_
