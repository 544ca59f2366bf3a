#include "robot-agent/frame_to_proto.h"

namespace semap::agent {
namespace {

void SetPose(const Pose2& pose, v1::Pose2D* out) {
  out->set_x(pose.x);
  out->set_y(pose.y);
  out->set_theta(pose.theta);
}

void SetScan(const LaserScan& scan, v1::LaserScan* out) {
  out->set_angle_min(scan.angle_min);
  out->set_angle_increment(scan.angle_increment);
  out->set_range_min(scan.range_min);
  out->set_range_max(scan.range_max);
  out->mutable_ranges()->Assign(scan.ranges.begin(), scan.ranges.end());
  out->mutable_intensities()->Assign(scan.intensities.begin(), scan.intensities.end());
  SetPose(scan.sensor_pose, out->mutable_sensor_pose());
}

}  // namespace

v1::SensorFrame ToProto(const SensorFrame& frame) {
  v1::SensorFrame out;
  out.set_site_id(frame.site_id);
  out.set_robot_id(frame.robot_id);
  out.set_session_id(frame.session_id);
  out.set_sequence(frame.sequence);
  out.set_timestamp(frame.timestamp);
  SetPose(frame.odometry, out.mutable_odometry());
  if (frame.scan) SetScan(*frame.scan, out.mutable_scan());
  if (frame.map_pose) {
    v1::RobotMapPose* pose = out.mutable_map_pose();
    SetPose(frame.map_pose->map_from_robot, pose->mutable_pose());
    pose->set_sigma_xy(frame.map_pose->sigma_xy_m);
    pose->set_sigma_theta(frame.map_pose->sigma_theta_rad);
  }
  if (frame.rgbd) {
    const RgbdImage& image = *frame.rgbd;
    v1::RgbdFrame* rgbd = out.mutable_rgbd();
    rgbd->set_width(image.width);
    rgbd->set_height(image.height);
    rgbd->set_depth(image.depth_le16.data(), image.depth_le16.size());
    rgbd->set_color(image.rgb.data(), image.rgb.size());
    rgbd->set_fx(image.fx);
    rgbd->set_fy(image.fy);
    rgbd->set_cx(image.cx);
    rgbd->set_cy(image.cy);
    v1::CameraPose* pose = rgbd->mutable_camera_pose();
    pose->set_x(image.camera_pose.x);
    pose->set_y(image.camera_pose.y);
    pose->set_z(image.camera_pose.z);
    pose->set_qw(image.camera_pose.qw);
    pose->set_qx(image.camera_pose.qx);
    pose->set_qy(image.camera_pose.qy);
    pose->set_qz(image.camera_pose.qz);
  }
  return out;
}

}  // namespace semap::agent
