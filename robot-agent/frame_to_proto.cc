#include "robot-agent/frame_to_proto.h"

namespace semap::agent {
namespace {

void SetPose(const Pose2& pose, v1::Pose2D* out) {
  out->set_x(pose.x);
  out->set_y(pose.y);
  out->set_theta(pose.theta);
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
  v1::LaserScan* scan = out.mutable_scan();
  scan->set_angle_min(frame.scan.angle_min);
  scan->set_angle_increment(frame.scan.angle_increment);
  scan->set_range_min(frame.scan.range_min);
  scan->set_range_max(frame.scan.range_max);
  scan->mutable_ranges()->Assign(frame.scan.ranges.begin(), frame.scan.ranges.end());
  scan->mutable_intensities()->Assign(frame.scan.intensities.begin(), frame.scan.intensities.end());
  SetPose(frame.scan.sensor_pose, scan->mutable_sensor_pose());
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
