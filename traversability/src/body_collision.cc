// FCL box against fcl::OcTree.

#include "slipnav/traversability/body_collision.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include <fcl/geometry/octree/octree.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/collision_object.h>
#include <octomap/OcTree.h>

namespace slipnav::traversability {

struct BodyCollision::Impl {
  std::shared_ptr<fcl::CollisionGeometryd> tree_geometry;
  std::shared_ptr<fcl::Boxd> box;
  std::unique_ptr<fcl::CollisionObjectd> tree_object;
};

namespace {

std::shared_ptr<const BodyCollision::Impl> Make(std::shared_ptr<octomap::OcTree> tree, const BodyBox& b);

}  // namespace

BodyBox BodyBoxFor(const slip::RobotModel& r) {
  BodyBox b;
  b.length_m = r.wheelbase_m() + 2.0 * r.wheel_radius_m;
  b.width_m = r.track_m;
  b.height_m = 0.25;
  b.clearance_m = 0.06;
  b.x_offset_m = 0.5 * (r.x_front_m - r.x_rear_m);
  return b;
}

BodyCollision::BodyCollision(const maps::OccupancyMap& occupancy, BodyBox box) : box_(box) {
  const double res = occupancy.resolution_m;
  if (!(res > 0.0) || !std::isfinite(res))
    throw std::invalid_argument("body collision: resolution " + std::to_string(res) + " m must be > 0");
  auto tree = std::make_shared<octomap::OcTree>(res);
  for (const auto& p : occupancy.occupied_W)
    tree->updateNode(octomap::point3d(static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z())),
                     true, true);
  tree->updateInnerOccupancy();
  cells_ = occupancy.occupied_W.empty() ? 0 : tree->getNumLeafNodes();
  impl_ = Make(std::move(tree), box_);
}

namespace {

std::shared_ptr<const BodyCollision::Impl> Make(std::shared_ptr<octomap::OcTree> tree, const BodyBox& b) {
  auto impl = std::make_shared<BodyCollision::Impl>();
  impl->tree_geometry = std::make_shared<fcl::OcTreed>(tree);
  impl->box = std::make_shared<fcl::Boxd>(b.length_m, b.width_m, b.height_m);
  impl->tree_object = std::make_unique<fcl::CollisionObjectd>(impl->tree_geometry);
  impl->tree_object->computeAABB();
  return impl;
}

}  // namespace

Eigen::Isometry3d BodyCollision::BoxPose(const Eigen::Vector3d& on_plane_W, const Eigen::Vector3d& n_W,
                                         double yaw_rad) const {
  const Eigen::Vector3d n = n_W.normalized();
  const Eigen::Vector3d h(std::cos(yaw_rad), std::sin(yaw_rad), 0.0);
  const Eigen::Vector3d x = (h - h.dot(n) * n).normalized();
  const Eigen::Vector3d y = n.cross(x);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear().col(0) = x;
  T.linear().col(1) = y;
  T.linear().col(2) = n;
  T.translation() = on_plane_W + box_.x_offset_m * x + (box_.clearance_m + 0.5 * box_.height_m) * n;
  return T;
}

bool BodyCollision::InCollision(const Eigen::Isometry3d& T_W_box) const {
  if (cells_ == 0) return false;
  // A collision object per query: the shared tree object is only read, so queries are thread safe.
  const fcl::CollisionObjectd body(impl_->box, T_W_box);
  fcl::CollisionRequestd request;  // one contact is enough
  fcl::CollisionResultd result;
  fcl::collide(&body, impl_->tree_object.get(), request, result);
  return result.isCollision();
}

}  // namespace slipnav::traversability
