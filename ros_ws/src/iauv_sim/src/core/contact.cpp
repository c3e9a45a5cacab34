#include "contact.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace iauv {

void require_in_range(const std::string& name, double value, double lower, double upper, bool lower_open) {
  const bool below = lower_open ? !(value > lower) : !(value >= lower);
  if (!std::isfinite(value) || below || value > upper) {
    throw std::invalid_argument(name + " must be finite and in " + (lower_open ? "(" : "[") + std::to_string(lower) +
                                ", " + std::to_string(upper) + "] (got " + std::to_string(value) + ")");
  }
}

void validate_contact_parameters(const ContactParameters& p) {
  const double inf = std::numeric_limits<double>::infinity();
  require_in_range("contact.stiffness", p.stiffness, 0.0, inf, true);
  require_in_range("contact.damping", p.damping, 0.0, inf);
  require_in_range("contact.static_friction", p.static_friction, 0.0, inf);
  require_in_range("contact.kinetic_friction", p.kinetic_friction, 0.0, inf);
  require_in_range("contact.friction_curve", p.friction_curve, 0.0, inf);
  require_in_range("contact.bristle_stiffness", p.bristle_stiffness, 0.0, inf, true);
  require_in_range("contact.bristle_damping", p.bristle_damping, 0.0, inf);
  require_in_range("contact.minimum_friction_force", p.minimum_friction_force, 0.0, inf, true);
  require_in_range("contact.bristle_release_time", p.bristle_release_time, 0.0, inf, true);
  require_in_range("contact.maximum_bristle_rate", p.maximum_bristle_rate, 0.0, inf, true);
  require_in_range("contact.bristle_damping_velocity", p.bristle_damping_velocity, 0.0, inf, true);
  if (p.floor_rim_points < 3) throw std::invalid_argument("contact.floor_rim_points must be at least 3");
}

ContactGeometry fingertip_cylinder_geometry(const Vector3& o9, const Vector3& x9, const Vector3& c_m,
                                            const Matrix3& r_c_rotation, double r_c, double half_length,
                                            double r_f) {
  ContactGeometry g;
  const Vector3 local = r_c_rotation.transpose() * (o9 - c_m);  // eq 11
  const double axial = std::abs(local.z());
  if (axial > half_length + r_f) return g;
  const double radial = std::hypot(local.x(), local.y());
  const double side = local.z() >= 0.0 ? 1.0 : -1.0;
  Vector3 normal_local;
  Vector3 point_local;
  bool on_base = false;
  if (axial <= half_length) {
    // Inside the slab of the cylinder: lateral surface, unless the centre is inside the cylinder and
    // nearer a base than the lateral surface.
    const bool inside = radial < r_c;
    on_base = inside && (half_length - axial) < (r_c - radial);
    if (!on_base && radial < 1e-12) on_base = true;  // on the axis the radial direction is undefined
    if (!on_base) {
      g.kind = ContactKind::kLateral;
      g.distance = radial - r_c - r_f;  // eq 12
      normal_local = Vector3(local.x() / radial, local.y() / radial, 0.0);
      point_local = Vector3(0.0, 0.0, local.z()) + r_c * normal_local;  // eq 15
    }
  } else if (radial <= r_c) {
    on_base = true;
  } else {
    // Beyond a base but within r_f of it, outside the radius: the rim (eqs 13-14). Eq 13's a is read
    // as the sagitta r_f - sqrt(r_f^2 - h^2), which makes eq 14 continuous with eq 12 at h = 0.
    const double h = axial - half_length;
    const double a = r_f - std::sqrt(std::max(r_f * r_f - h * h, 0.0));
    g.kind = ContactKind::kEdge;
    g.distance = radial - r_c - r_f + a;  // eq 14
    normal_local = Vector3(local.x() / radial, local.y() / radial, 0.0);  // N^loc as in the paper
    point_local = Vector3(0.0, 0.0, side * half_length) + r_c * normal_local;  // the rim point
  }
  if (on_base) {
    g.kind = ContactKind::kBase;
    g.distance = axial - half_length - r_f;
    normal_local = Vector3(0.0, 0.0, side);
    point_local = Vector3(local.x(), local.y(), side * half_length);
  }
  g.normal = r_c_rotation * normal_local;  // eq 16
  g.point_b = c_m + r_c_rotation * point_local;
  g.point_a = g.point_b + g.distance * g.normal;  // eq 15, cont_f = cont_c + D N
  // Figure 11: the fingertip and the cylinder must "see" each other.
  const bool facing = x9.dot(-g.normal) >= 0.0;
  g.active = facing && g.distance < 0.0;
  return g;
}

ContactGeometry cylinder_floor_geometry(const Vector3& c_m, const Matrix3& r_c_rotation, double r_c,
                                        double half_length, double z_floor,
                                        const std::vector<Eigen::Vector2d>& rim_directions) {
  ContactGeometry g;
  const Vector3 axis = r_c_rotation.col(2);
  // Lowest point of the cylinder: no rim point can be below the floor when this is above it.
  const double reach = half_length * std::abs(axis.z()) + r_c * std::sqrt(std::max(0.0, 1.0 - axis.z() * axis.z()));
  if (c_m.z() - reach > z_floor) return g;
  const Vector3 e1 = r_c_rotation.col(0);
  const Vector3 e2 = r_c_rotation.col(1);
  double deepest = 0.0;
  double weight = 0.0;
  Vector3 centroid = Vector3::Zero();
  int below[2] = {0, 0};
  for (int rim = 0; rim < 2; ++rim) {
    const Vector3 centre = c_m + (rim == 0 ? -half_length : half_length) * axis;
    for (const Eigen::Vector2d& direction : rim_directions) {
      const Vector3 p = centre + r_c * (direction.x() * e1 + direction.y() * e2);
      const double depth = z_floor - p.z();
      if (depth <= 0.0) continue;
      deepest = std::max(deepest, depth);
      centroid += depth * p;
      weight += depth;
      ++below[rim];
    }
  }
  if (weight <= 0.0) return g;
  centroid /= weight;
  centroid.z() = z_floor;
  g.active = true;
  g.kind = (below[0] >= 3 || below[1] >= 3) ? ContactKind::kFloorBase : ContactKind::kFloorEdge;
  g.distance = -deepest;
  g.normal = Vector3::UnitZ();
  g.point_b = centroid;
  g.point_a = centroid + g.distance * g.normal;
  return g;
}

ContactGeometry sphere_floor_geometry(const Vector3& centre, double radius, double z_floor) {
  ContactGeometry g;
  g.distance = centre.z() - z_floor - radius;
  if (g.distance >= 0.0) return g;
  g.active = true;
  g.kind = ContactKind::kFloorSphere;
  g.normal = Vector3::UnitZ();
  g.point_b = Vector3(centre.x(), centre.y(), z_floor);
  g.point_a = g.point_b + g.distance * g.normal;
  return g;
}

double friction_coefficient(double sliding_speed, const ContactParameters& p) {
  return p.kinetic_friction + (p.static_friction - p.kinetic_friction) * std::exp(-p.friction_curve * sliding_speed);
}

double normal_force(double distance, double normal_velocity, const ContactParameters& p) {
  return std::max(0.0, p.stiffness * (-distance) - p.damping * normal_velocity);
}

FrictionResult lugre_friction(const Vector3& bristle, const Vector3& tangential_velocity, const Vector3& normal,
                              double normal_force_magnitude, const ContactParameters& p) {
  FrictionResult result;
  const Vector3 normal_part = bristle.dot(normal) * normal;
  const Vector3 tangential = bristle - normal_part;
  const double speed = tangential_velocity.norm();
  const double g =
      std::max(friction_coefficient(speed, p) * normal_force_magnitude, p.minimum_friction_force);
  const double rate = std::min(p.bristle_stiffness * speed / g, p.maximum_bristle_rate);
  result.bristle_rate = tangential_velocity - rate * tangential - normal_part / p.bristle_release_time;
  const Vector3 rate_tangential = result.bristle_rate - result.bristle_rate.dot(normal) * normal;
  const double deflection = tangential.norm();
  const double limit = g / p.bristle_stiffness;
  const Vector3 saturated = deflection > limit ? Vector3(tangential * (limit / deflection)) : tangential;
  const double damping_fade = speed / p.bristle_damping_velocity;
  const double damping = p.bristle_damping * std::exp(-damping_fade * damping_fade);
  result.force = -(p.bristle_stiffness * saturated + damping * rate_tangential);
  return result;
}

Vector3 released_bristle_rate(const Vector3& bristle, const ContactParameters& p) {
  return -bristle / p.bristle_release_time;
}

}  // namespace iauv
