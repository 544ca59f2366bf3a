// How SitePipeline::ProcessFrame places a frame in the map frame: at the pose the robot
// gives (its own localiser's), checked against the map; a frame without a scan by its
// odometry from the session's placement; any other by the session's localiser (thesis
// 3.4.2), or, in the session that defines the map, by its odometry.

#include "core/pipeline/site_pipeline.h"

namespace semap {

void SitePipeline::Place(SessionPerception& perception, const SensorFrame& frame, FrameResult& result) {
  if (frame.map_pose) return PlaceAtRobotPose(perception, frame, result);
  if (!frame.scan) return PlaceByOdometry(perception, frame, result);
  if (perception.robot_map_from_odom) {
    // The robot's localiser fell silent: ours tracks on from where it left off.
    perception.localiser.ResumeTracking(*perception.robot_map_from_odom);
    perception.robot_map_from_odom.reset();
  }
  Localise(perception, frame, result);
}

void SitePipeline::PlaceAtRobotPose(SessionPerception& perception, const SensorFrame& frame, FrameResult& result) {
  result.map_from_robot = frame.map_pose->map_from_robot;
  result.placement = Placement::kRobotPose;
  if (perception.defines_map_frame && perception.poses_define_map) {
    result.confidence = 1.0;  // its poses make the map
  } else if (frame.scan) {
    result.robot_pose = robot_pose_check_.Check(*frame.scan, *frame.map_pose, distance_field_);
    result.confidence = result.robot_pose.score;
    if (result.robot_pose.agreement == RobotPoseAgreement::kAgrees) {
      // Within the tolerance, where the scan fits is the better of the two.
      result.map_from_robot = result.robot_pose.scan_fits;
      result.confidence = result.robot_pose.fit_score;
    }
  }  // else unchecked, confidence 0: nothing saw the map
  // Only a pose the scan does not contradict places the frames that come without one.
  if (Perceives(result)) perception.robot_map_from_odom = result.map_from_robot * frame.odometry.Inverse();
}

void SitePipeline::PlaceByOdometry(SessionPerception& perception, const SensorFrame& frame, FrameResult& result) {
  const Localiser::Estimate& estimate = perception.localiser.estimate();
  if (perception.robot_map_from_odom) {
    result.map_from_robot = *perception.robot_map_from_odom * frame.odometry;
    result.placement = Placement::kRobotPose;
  } else if (perception.defines_map_frame) {
    result.map_from_robot = estimate.map_from_odom * frame.odometry;
    result.placement = Placement::kOdometryAsMapFrame;
    result.confidence = 1.0;
  } else if (estimate.localised) {
    result.map_from_robot = estimate.map_from_odom * frame.odometry;
    result.placement = Placement::kLocalised;
    result.confidence = estimate.score;
  } else {
    result.placement = Placement::kNotLocalised;
  }
}

void SitePipeline::Localise(SessionPerception& perception, const SensorFrame& frame, FrameResult& result) {
  const LaserScan& scan = *frame.scan;
  if (perception.defines_map_frame) {
    // The odometry frame is the map frame, unless matching (or a robot's given poses,
    // before this frame) has moved it.
    result.map_from_robot = perception.localiser.estimate().map_from_odom * frame.odometry;
    if (options_.match_defining_scans) {
      const Localiser::Estimate estimate =
          perception.localiser.UpdateMapping(frame.odometry, scan, distance_field_, &static_map_.grid());
      result.map_from_robot = estimate.map_from_odom * frame.odometry;
    }
    result.placement = Placement::kOdometryAsMapFrame;
    result.confidence = 1.0;
    return;
  }
  free_cells_.Update(static_map_.grid());
  const Localiser::Estimate estimate =
      perception.localiser.Update(frame.odometry, scan, distance_field_, free_cells_, &static_map_.grid());
  result.confidence = estimate.score;
  result.placement = estimate.localised ? Placement::kLocalised : Placement::kNotLocalised;
  result.map_from_robot = estimate.map_from_odom * frame.odometry;
}

bool SitePipeline::Perceives(const FrameResult& result) {
  if (result.placement == Placement::kNotLocalised) return false;
  const RobotPoseAgreement agreement = result.robot_pose.agreement;
  return agreement != RobotPoseAgreement::kDisagrees && agreement != RobotPoseAgreement::kUnconfirmed;
}

}  // namespace semap
