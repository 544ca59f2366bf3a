#include "server/conversions.h"

#include <cmath>

#include "absl/strings/str_cat.h"

namespace semap::server {

grpc::Status ToGrpcStatus(const absl::Status& status) {
  if (status.ok()) return grpc::Status::OK;
  return grpc::Status(static_cast<grpc::StatusCode>(status.code()), std::string(status.message()));
}

Pose2 FromProto(const v1::Pose2D& pose) { return {pose.x(), pose.y(), pose.theta()}; }

v1::Pose2D ToProto(const Pose2& pose) {
  v1::Pose2D out;
  out.set_x(pose.x);
  out.set_y(pose.y);
  out.set_theta(pose.theta);
  return out;
}

LaserScan FromProto(const v1::LaserScan& in) {
  LaserScan scan;
  scan.angle_min = in.angle_min();
  scan.angle_increment = in.angle_increment();
  scan.range_min = in.range_min();
  scan.range_max = in.range_max();
  scan.ranges.assign(in.ranges().begin(), in.ranges().end());
  scan.intensities.assign(in.intensities().begin(), in.intensities().end());
  scan.sensor_pose = FromProto(in.sensor_pose());
  return scan;
}

SensorFrame FromProto(const v1::SensorFrame& in) {
  SensorFrame frame;
  frame.site_id = in.site_id();
  frame.robot_id = in.robot_id();
  frame.session_id = in.session_id();
  frame.sequence = in.sequence();
  frame.timestamp = in.timestamp();
  frame.odometry = FromProto(in.odometry());
  // Whether a frame without a scan is acceptable is validation's to say (ValidateFrame).
  if (in.has_scan()) frame.scan = FromProto(in.scan());
  if (in.has_map_pose()) {
    const v1::RobotMapPose& pose = in.map_pose();
    // A pose left out is not the origin: NaN, which validation names.
    const Pose2 given = pose.has_pose() ? FromProto(pose.pose()) : Pose2{std::nan(""), std::nan(""), std::nan("")};
    frame.map_pose = RobotMapPose{given, pose.sigma_xy(), pose.sigma_theta()};
  }
  if (in.has_rgbd()) {
    const v1::RgbdFrame& rgbd = in.rgbd();
    RgbdImage image;
    image.width = rgbd.width();
    image.height = rgbd.height();
    image.depth_le16.assign(rgbd.depth().begin(), rgbd.depth().end());
    image.rgb.assign(rgbd.color().begin(), rgbd.color().end());
    image.fx = rgbd.fx();
    image.fy = rgbd.fy();
    image.cx = rgbd.cx();
    image.cy = rgbd.cy();
    // An absent pose reads as all zeros, which validation rejects as a non-unit quaternion.
    const v1::CameraPose& p = rgbd.camera_pose();
    image.camera_pose = {p.x(), p.y(), p.z(), p.qw(), p.qx(), p.qy(), p.qz()};
    frame.rgbd = std::move(image);
  }
  return frame;
}

v1::SessionInfo ToProto(const SessionRecord& session) {
  v1::SessionInfo out;
  out.set_session_id(session.session_id);
  out.set_robot_id(session.robot_id);
  out.set_started_at(session.started_at);
  out.set_last_frame_at(session.last_frame_at);
  out.set_frames_accepted(session.frames_accepted);
  out.set_frames_rejected(session.frames_rejected);
  out.set_last_sequence(session.last_sequence);
  return out;
}

}  // namespace semap::server
