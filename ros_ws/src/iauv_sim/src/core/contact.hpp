// Contact model of the I-AUV (Ridolfi et al. 2015, section "Contact model description", eqs 11-20).
//
// Geometry: a fingertip sphere against the lateral surface, the rims and the flat bases of the
// cylindrical object; the object's rims against the flat sea floor; a fingertip against the floor.
// Forces: spring-damper normal force that never pulls (eq 18), friction with the Stribeck curve of
// eq 19 through the LuGre bristle model, whose steady sliding force is eq 20 and whose bristle
// stiffness is the "finite slope for small sliding values" the paper asks for against chattering.
#pragma once

#include <Eigen/Core>
#include <limits>
#include <string>
#include <vector>

namespace iauv {

// The value of a physical parameter nobody set: the model refuses it at construction.
constexpr double kUnset = std::numeric_limits<double>::quiet_NaN();

// Throws std::invalid_argument("<name> must be ... (got <value>)") unless lower <= value (< or <= upper).
void require_in_range(const std::string& name, double value, double lower, double upper, bool lower_open = false);

using Vector3 = Eigen::Vector3d;
using Matrix3 = Eigen::Matrix3d;

enum class ContactKind : int {
  kLateral = 0,      // eq 12
  kEdge = 1,         // eqs 13-14
  kBase = 2,         // flat base of the cylinder (beyond the paper, which has no base branch)
  kFloorBase = 3,    // object base on the floor (several rim points below the floor)
  kFloorEdge = 4,    // object on one rim point
  kFloorSphere = 5,  // fingertip on the floor
};

// Every value comes from the robot's parameters (config/iauv.yaml, "contact"); none has a default, and
// the model refuses a value that is not finite and in range (validate_contact_parameters).
struct ContactParameters {
  double stiffness = kUnset;        // k_n [N/m], Table 6
  double damping = kUnset;          // c_n [N s/m], Table 6
  double static_friction = kUnset;  // mu_s, Table 6
  double kinetic_friction = kUnset; // mu_k, Table 6
  double friction_curve = kUnset;   // k [s/m], Table 6
  double bristle_stiffness = kUnset;       // sigma_0 [N/m]
  double bristle_damping = kUnset;         // sigma_1 [N s/m]
  double minimum_friction_force = kUnset;  // g_min [N]
  double bristle_release_time = kUnset;    // [s]
  double maximum_bristle_rate = kUnset;    // bound on sigma0 |s| / g [1/s] (explicit stability)
  double bristle_damping_velocity = kUnset;  // v_d of sigma1(v) = sigma1 exp(-(v/v_d)^2) [m/s]
  int floor_rim_points = 0;
};

// Throws std::invalid_argument naming the first parameter that is unset, not finite or out of range.
void validate_contact_parameters(const ContactParameters& p);

// Where two bodies touch, before forces: all vectors in the world frame.
struct ContactGeometry {
  bool active = false;
  ContactKind kind = ContactKind::kLateral;
  double distance = 0.0;  // D of eqs 12/14: negative when the bodies overlap [m]
  Vector3 normal = Vector3::UnitZ();  // unit, outward from body b (cylinder or floor) towards body a
  Vector3 point_b = Vector3::Zero();  // contact point on body b (eq 16: cont_c)
  Vector3 point_a = Vector3::Zero();  // contact point on body a (eq 16: cont_f = cont_c + D N)
};

// Fingertip sphere (centre O9 = origin of D-H frame 9, radius r_f) against the cylinder of centre c_m,
// orientation R_c (axis = third column), radius r_c and half-length h (eqs 11-16). x9 is the direction
// of the second phalanx; the contact exists only where x9 . (-N) >= 0 (Figure 11).
ContactGeometry fingertip_cylinder_geometry(const Vector3& o9, const Vector3& x9, const Vector3& c_m,
                                            const Matrix3& r_c_rotation, double r_c, double half_length,
                                            double r_f);

// Lowest contact of the cylinder's two rims (each sampled at n points) with the floor plane z = z_floor.
// The contact point is the penetration-weighted centroid of the rim points below the floor and the
// distance is the deepest penetration: a base lying flat gets the full k_n at its centre (the
// object at rest sinks by its net weight / k_n) and a tilt moves the point towards the lower side.
// rim_directions: (cos, sin) of the sample angles.
ContactGeometry cylinder_floor_geometry(const Vector3& c_m, const Matrix3& r_c_rotation, double r_c,
                                        double half_length, double z_floor,
                                        const std::vector<Eigen::Vector2d>& rim_directions);

// Fingertip sphere against the floor plane.
ContactGeometry sphere_floor_geometry(const Vector3& centre, double radius, double z_floor);

// eq 19: mu = mu_k + (mu_s - mu_k) exp(-k |s_t|).
double friction_coefficient(double sliding_speed, const ContactParameters& p);

// eq 18: |f_N| = max(0, k_n (-D) - c_n s_N), a spring-damper that never pulls.
double normal_force(double distance, double normal_velocity, const ContactParameters& p);

struct FrictionResult {
  Vector3 force = Vector3::Zero();          // friction force on body a [N]
  Vector3 bristle_rate = Vector3::Zero();   // dz/dt [m/s]
};

// LuGre friction (Canudas de Wit et al. 1995) on the tangent plane of normal N:
//   dz/dt = s_t - min(sigma0 |s_t| / g, r_max) z_t - z_n / t_release,  g = max(mu(|s_t|) f_N, g_min),
//   F_t = -(sigma0 sat(z_t, g / sigma0) + sigma1 exp(-(|s_t|/v_d)^2) dz_t/dt).
// In steady sliding F_t = -mu(|s_t|) f_N s_t/|s_t| (eq 20); near zero sliding it is a stiff spring-damper.
// The rate bound r_max and the saturation of the deflection at its steady-sliding value g / sigma0 keep
// the bristle equation stable for an explicit integrator at light load and fast slip without changing
// the steady force; the velocity-dependent bristle damping (Olsson et al. 1998) keeps it dissipative.
FrictionResult lugre_friction(const Vector3& bristle, const Vector3& tangential_velocity, const Vector3& normal,
                              double normal_force_magnitude, const ContactParameters& p);

// Bristles of an open contact relax to zero.
Vector3 released_bristle_rate(const Vector3& bristle, const ContactParameters& p);

}  // namespace iauv
