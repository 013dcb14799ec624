#include "adept_sim/world/sweep.h"

#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/distance.h>

#include <cmath>

namespace somaplan::sim {

Eigen::Isometry3d Motion::at(double t) const {
  const Eigen::Quaterniond qa(from.linear()), qb(to.linear());
  Eigen::Isometry3d p = Eigen::Isometry3d::Identity();
  p.linear() = qa.slerp(t, qb).toRotationMatrix();
  p.translation() = (1 - t) * from.translation() + t * to.translation();
  return p;
}

double Motion::angle() const {
  return Eigen::AngleAxisd(from.linear().transpose() * to.linear()).angle();
}

double Motion::speed_bound(double r) const {
  return (to.translation() - from.translation()).norm() + angle() * r;
}

Aabb aabb(const Eigen::Vector3d& half, const Eigen::Isometry3d& pose) {
  const Eigen::Vector3d e = pose.linear().cwiseAbs() * half;
  return {pose.translation() - e, pose.translation() + e};
}

Aabb swept_aabb(const Eigen::Vector3d& half, const Eigen::Isometry3d& local, const Motion& m) {
  Aabb a = aabb(half, m.from * local);
  a.extend(aabb(half, m.to * local));
  // A turning body may bulge beyond both ends by up to (1 - cos(angle/2)) of its radius.
  const double r = local.translation().norm() + half.norm();
  const double bulge = m.angle() > 1e-12 ? r * (1 - std::cos(m.angle() / 2)) + 1e-9 : 0.0;
  a.lo.array() -= bulge;
  a.hi.array() += bulge;
  return a;
}

double penetration(const fcl::Boxd& a, const Eigen::Isometry3d& pa, const fcl::Boxd& b,
                   const Eigen::Isometry3d& pb) {
  fcl::CollisionRequestd req(1, true);
  fcl::CollisionResultd res;
  if (fcl::collide(&a, pa, &b, pb, req, res) == 0) return 0;
  return res.numContacts() ? res.getContact(0).penetration_depth : 0;
}

std::optional<Contact> swept_contact(const fcl::Boxd& moving, const Eigen::Isometry3d& local,
                                     const Motion& motion, const fcl::Boxd& fixed,
                                     const Eigen::Isometry3d& fixed_pose, double slack_mm) {
  const double radius = local.translation().norm() + 0.5 * moving.side.norm();
  const double bound = motion.speed_bound(radius);
  fcl::DistanceRequestd req;
  double t = 0;
  for (int iter = 0; iter < 100000; ++iter) {
    const Eigen::Isometry3d pose = motion.at(t) * local;
    fcl::DistanceResultd res;
    const double d = fcl::distance(&moving, pose, &fixed, fixed_pose, req, res);
    if (d <= 0) {
      Contact c{t, 0};
      for (int k = 0; k <= 8; ++k) {
        const double s = t + (1 - t) * k / 8.0;
        c.depth = std::max(c.depth, penetration(moving, motion.at(s) * local, fixed, fixed_pose));
      }
      return c;
    }
    if (t >= 1 || bound <= 0) return std::nullopt;
    t = std::min(1.0, t + (d + slack_mm) / bound);
  }
  return std::nullopt;
}

}  // namespace somaplan::sim
