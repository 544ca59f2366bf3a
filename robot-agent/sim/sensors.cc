#include "robot-agent/sim/sensors.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <thread>

#include <Eigen/Geometry>

#include "absl/strings/str_cat.h"

namespace semap::sim {
namespace {

constexpr double kDegree = std::numbers::pi / 180.0;

uint8_t Channel(double v) { return static_cast<uint8_t>(std::clamp(std::lround(v), 0l, 255l)); }

Eigen::Quaterniond RobotFromCameraRotation(const CameraModel& camera) {
  // Camera axes (x right, y down, z forward) in the robot frame (x forward, y left, z up),
  // then pitched down about the robot's y axis.
  Eigen::Matrix3d axes;
  axes.col(0) = Eigen::Vector3d(0, -1, 0);
  axes.col(1) = Eigen::Vector3d(0, 0, -1);
  axes.col(2) = Eigen::Vector3d(1, 0, 0);
  const Eigen::AngleAxisd pitch(camera.tilt_down_deg * kDegree, Eigen::Vector3d::UnitY());
  return Eigen::Quaterniond(pitch.toRotationMatrix() * axes);
}

}  // namespace

LaserScan SimulateLaser(const Scene& scene, const Pose2& map_from_robot, const LaserModel& laser,
                        std::mt19937_64& rng, std::vector<int32_t>* beam_ids) {
  LaserScan scan;
  scan.angle_min = static_cast<float>(laser.angle_min);
  scan.angle_increment = static_cast<float>(laser.angle_increment);
  scan.range_min = static_cast<float>(laser.range_min);
  scan.range_max = static_cast<float>(laser.range_max);
  scan.sensor_pose = laser.sensor_pose;
  scan.ranges.resize(laser.beams);
  if (beam_ids) beam_ids->assign(laser.beams, kNoHit);
  const Pose2 map_from_sensor = map_from_robot * laser.sensor_pose;
  std::normal_distribution<double> unit(0.0, 1.0);
  std::uniform_real_distribution<double> coin(0.0, 1.0);
  for (int i = 0; i < laser.beams; ++i) {
    const double a = map_from_sensor.theta + scan.BeamAngle(static_cast<std::size_t>(i));
    const std::optional<Scene::LaserHit> hit = scene.CastLaser(
        map_from_sensor.translation(), {std::cos(a), std::sin(a)}, laser.height_m, laser.range_max);
    // Draw the same random numbers whatever happens, so one beam's fate never shifts the
    // noise of the others.
    const double noise = unit(rng), drop = coin(rng);
    double range = laser.range_max;
    if (hit) {
      if (beam_ids) (*beam_ids)[i] = hit->id;
      if (drop >= hit->surface.dropout) {
        const double base = hit->distance <= 10.0 ? laser.noise_sigma_m : laser.far_noise_sigma_m;
        const double sigma = std::hypot(base, hit->surface.extra_noise_m);
        range = std::clamp(hit->distance + sigma * noise, laser.range_min, laser.range_max);
      }
    }
    scan.ranges[i] = static_cast<float>(range);
  }
  return scan;
}

CameraPose CameraModel::RobotFromCamera() const {
  const Eigen::Quaterniond q = RobotFromCameraRotation(*this);
  return {mount_x_m, 0.0, mount_z_m, q.w(), q.x(), q.y(), q.z()};
}

RgbdImage SimulateCamera(const Scene& scene, const Pose2& map_from_robot, const CameraModel& camera,
                         double illumination, std::mt19937_64& rng, std::vector<int32_t>* pixel_ids) {
  RgbdImage image;
  image.width = camera.width;
  image.height = camera.height;
  image.fx = (camera.width / 2.0) / std::tan(camera.horizontal_fov_deg * kDegree / 2);
  image.fy = (camera.height / 2.0) / std::tan(camera.vertical_fov_deg * kDegree / 2);
  image.cx = camera.width / 2.0;
  image.cy = camera.height / 2.0;
  image.camera_pose = camera.RobotFromCamera();
  const std::size_t pixels = static_cast<std::size_t>(camera.width) * camera.height;
  image.depth_le16.assign(2 * pixels, 0);
  image.rgb.assign(3 * pixels, 0);
  if (pixel_ids) pixel_ids->assign(pixels, kNoHit);

  const Eigen::Matrix3d map_from_robot_rotation =
      Eigen::AngleAxisd(map_from_robot.theta, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Matrix3d map_from_camera = map_from_robot_rotation * RobotFromCameraRotation(camera).toRotationMatrix();
  const Eigen::Vector3d origin = Eigen::Vector3d(map_from_robot.x, map_from_robot.y, 0.0) +
                                 map_from_robot_rotation * Eigen::Vector3d(camera.mount_x_m, 0.0, camera.mount_z_m);
  const Eigen::Vector3d light = Eigen::Vector3d(0.3, 0.2, 1.0).normalized();
  // Beyond the usable depth the camera measures nothing, but the ground truth still says
  // what is there, up to a generous horizon.
  const double horizon = 3.0 * camera.max_depth_m;
  // The horizontal half field of view of the image corners, with margin for the tilt.
  const double half_diagonal = std::atan(std::hypot(std::tan(camera.horizontal_fov_deg * kDegree / 2),
                                                    std::tan(camera.vertical_fov_deg * kDegree / 2)));
  const Scene::Visible visible =
      scene.InWedge(origin.head<2>(), map_from_robot.theta, half_diagonal + 0.05, horizon);
  // Each row has its own noise stream seeded from the frame's, so rows can be rendered
  // on several threads and the image is still the same for the same seed.
  const uint64_t frame_seed = rng();
  auto render_rows = [&](uint32_t first_row, uint32_t end_row) {
    for (uint32_t v = first_row; v < end_row; ++v) {
      std::mt19937_64 row_rng(frame_seed ^ (0x9E3779B97F4A7C15ull * (v + 1)));
      std::normal_distribution<double> unit(0.0, 1.0);
      for (uint32_t u = 0; u < camera.width; ++u) {
        const Eigen::Vector3d ray_camera((u + 0.5 - image.cx) / image.fx, (v + 0.5 - image.cy) / image.fy, 1.0);
        const Eigen::Vector3d unit_camera = ray_camera.normalized();
        const std::optional<Scene::CameraHit> hit =
            scene.CastCamera(origin, map_from_camera * unit_camera, horizon, visible);
        const double depth_noise = unit(row_rng), nr = unit(row_rng), ng = unit(row_rng), nb = unit(row_rng);
        if (!hit) continue;
        const std::size_t i = static_cast<std::size_t>(v) * camera.width + u;
        if (pixel_ids) (*pixel_ids)[i] = hit->id;
        const double depth = hit->distance * unit_camera.z();  // along the optical axis
        if (depth >= camera.min_depth_m && depth <= camera.max_depth_m) {
          const double noisy = depth + camera.depth_noise_per_m2 * depth * depth * depth_noise;
          const auto mm = static_cast<uint16_t>(std::clamp(std::lround(noisy * 1000.0), 1l, 65535l));
          image.SetDepthMm(i, mm);
        }
        const double shade = illumination * (0.55 + 0.45 * std::abs(hit->normal.dot(light)));
        image.rgb[3 * i] = Channel(hit->colour.r * shade + camera.colour_noise * nr);
        image.rgb[3 * i + 1] = Channel(hit->colour.g * shade + camera.colour_noise * ng);
        image.rgb[3 * i + 2] = Channel(hit->colour.b * shade + camera.colour_noise * nb);
      }
    }
  };
  const unsigned threads = std::clamp(std::thread::hardware_concurrency(), 1u, 8u);
  if (threads == 1 || camera.height < 64) {
    render_rows(0, camera.height);
  } else {
    std::vector<std::thread> workers;
    for (unsigned k = 0; k < threads; ++k) {
      workers.emplace_back(render_rows, camera.height * k / threads, camera.height * (k + 1) / threads);
    }
    for (std::thread& w : workers) w.join();
  }
  return image;
}

Pose2 Odometry::Step(const Pose2& true_before, const Pose2& true_after) {
  const Pose2 delta = true_before.Inverse() * true_after;
  std::normal_distribution<double> unit(0.0, 1.0);
  const double distance = std::hypot(delta.x, delta.y);
  const double scale = 1.0 + model_.scale_error + model_.translation_noise * unit(rng_);
  const double turn = delta.theta * (1.0 + model_.rotation_noise * unit(rng_)) +
                      model_.rotation_per_metre * distance * unit(rng_) + model_.heading_bias_per_metre * distance;
  pose_ = pose_ * Pose2{delta.x * scale, delta.y * scale, turn};
  return pose_;
}

absl::StatusOr<OdometryModel> OdometryByName(const std::string& name) {
  if (name == "default") return OdometryModel{};
  if (name == "exact") return OdometryModel{0.0, 0.0, 0.0, 0.0, 0.0};
  if (name == "scale1") return OdometryModel{0.01, 0.01, 0.01, 0.01, 0.0};
  if (name == "scale3") return OdometryModel{0.03, 0.03, 0.01, 0.03, 0.0};
  if (name == "bias") {
    OdometryModel bias;
    bias.heading_bias_per_metre = 2.0 * kDegree;
    return bias;
  }
  return absl::InvalidArgumentError(
      absl::StrCat("unknown odometry model '", name, "'; use exact, scale1, scale3, bias or default"));
}

}  // namespace semap::sim
