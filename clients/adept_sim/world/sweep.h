// Continuous collision of two boxes, one moving, by conservative advancement over FCL distance
// queries: from t = 0 the moving box advances by (distance + slack) / (its fastest point's speed
// bound), so no contact deeper than `slack` is stepped over, however fast or thin the bodies
// (FCL 0.7's own continuousCollide misses box-box contacts under rotation; its distance and
// collision queries are exact for boxes).
//
// A motion is the tool's path: position on the straight line, orientation turned uniformly
// about one axis (slerp), from `from` at t = 0 to `to` at t = 1.
#pragma once

#include <fcl/geometry/shape/box.h>
#include <Eigen/Geometry>
#include <optional>

namespace somaplan::sim {

struct Motion {
  Eigen::Isometry3d from = Eigen::Isometry3d::Identity(), to = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d at(double t) const;
  // An upper bound on the speed (mm per unit t) of a point at distance r from the tool origin.
  double speed_bound(double r) const;
  double angle() const;  // radians turned
};

struct Contact {
  double t = 0;      // first contact, 0..1
  double depth = 0;  // deepest penetration (mm) sampled from t to the end of the motion
};

// A moving box (pose = motion.at(t) * local) against a fixed one. nullopt: no contact.
std::optional<Contact> swept_contact(const fcl::Boxd& moving, const Eigen::Isometry3d& local,
                                     const Motion& motion, const fcl::Boxd& fixed,
                                     const Eigen::Isometry3d& fixed_pose, double slack_mm);

// Penetration depth of two boxes at the given poses (0 when apart).
double penetration(const fcl::Boxd& a, const Eigen::Isometry3d& pa, const fcl::Boxd& b,
                   const Eigen::Isometry3d& pb);

// The axis-aligned bounds of a box (half extents `half`) at pose.
struct Aabb {
  Eigen::Vector3d lo, hi;
  bool overlaps(const Aabb& o, double margin = 0) const {
    return (lo.array() < o.hi.array() + margin).all() && (o.lo.array() < hi.array() + margin).all();
  }
  void extend(const Aabb& o) {
    lo = lo.cwiseMin(o.lo);
    hi = hi.cwiseMax(o.hi);
  }
};
Aabb aabb(const Eigen::Vector3d& half, const Eigen::Isometry3d& pose);
// Bounds of the box over the whole motion.
Aabb swept_aabb(const Eigen::Vector3d& half, const Eigen::Isometry3d& local, const Motion& m);

}  // namespace somaplan::sim
