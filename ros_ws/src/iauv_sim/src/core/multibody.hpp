// The I-AUV multibody model: free-floating vehicle with arm and gripper (Pinocchio on the URDF), the
// object as a free rigid body, the flat sea floor; Fossen hydrodynamics per body as generalized forces
// with the added mass in the mass matrix; contacts; thrusters and joint drives with saturation and rate
// limits; a fixed-step explicit Runge-Kutta integrator. Units SI; world frame z up (REP-103).
//
// Paper references: Ridolfi et al. (2015), eqs 4-5 (vehicle), 8-9 (links), 10 (fingers), 11-20 (contact),
// 36-37 (thrusters), Table 7 (solver). Pinocchio is hidden behind a pointer to implementation so that
// only multibody.cpp compiles its headers.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "contact.hpp"

namespace iauv {

using Vector6 = Eigen::Matrix<double, 6, 1>;
using VectorX = Eigen::VectorXd;
using Matrix4 = Eigen::Matrix4d;

// A body with hydrodynamic and hydrostatic forces (eq 9), rigidly attached to a URDF link.
struct HydroBodyParameters {
  std::string name;
  std::string link;
  Matrix4 origin = Matrix4::Identity();  // link frame -> hydrodynamic frame (centre of volume, x = major axis)
  Vector6 added_mass = Vector6::Zero();         // diag(M_A) in the hydrodynamic frame [kg, kg m^2]
  Vector6 linear_damping = Vector6::Zero();     // diag(D_l) [N s/m, N m s/rad]
  Vector6 quadratic_damping = Vector6::Zero();  // diag(D_q) [N s^2/m^2, N m s^2/rad^2]
  double volume = 0.0;                          // displaced volume [m^3]; buoyancy acts at the origin
};

// The physical values of these structs come from the parameter files (config/iauv.yaml, object.yaml,
// scenario.yaml) through iauv_sim.physics.model; none has a default, and the model refuses a value that is
// unset, not finite or out of range when it is built.
struct ObjectParameters {
  bool enabled = true;
  double radius = kUnset;       // Table 8 [m]
  double half_length = kUnset;  // Table 8 [m]
  double mass = kUnset;         // Table 8 [kg]
  Eigen::Vector3d inertia = Eigen::Vector3d::Constant(kUnset);  // principal, about the centre [kg m^2]
  double volume = kUnset;       // [m^3]
};

struct ActuatorParameters {
  std::vector<Eigen::Vector3d> thruster_positions;   // P_mi in base_link [m] (eq 37)
  std::vector<Eigen::Vector3d> thruster_directions;  // V_i, unit (eq 37)
  double max_thrust = kUnset;         // [N]
  double thrust_rate_limit = kUnset;  // [N/s]
  VectorX effort_limit;              // per actuated joint [N m]
  VectorX effort_rate_limit;         // [N m/s]
  VectorX joint_damping;             // viscous friction [N m s/rad]
  VectorX armature;                  // reflected rotor inertia [kg m^2]
  // Mechanical end stops at the URDF position limits: tau = -k (q - q_limit) - d dq/dt beyond a limit.
  VectorX stop_stiffness;            // [N m/rad]
  VectorX stop_damping;              // [N m s/rad]
};

struct EnvironmentParameters {
  double water_density = kUnset;  // [kg/m^3]
  double gravity = kUnset;        // [m/s^2]
  bool gravity_enabled = true;
  bool buoyancy_enabled = true;
  bool hydrodynamics_enabled = true;  // added mass, C_A, damping, Froude-Krylov
  bool added_mass_enabled = true;
  bool contacts_enabled = true;
  double floor_z = kUnset;            // sea floor height in world [m]
  Eigen::Vector3d current = Eigen::Vector3d::Zero();            // v_c in world [m/s]
  Eigen::Vector3d current_amplitude = Eigen::Vector3d::Zero();  // sinusoidal part [m/s]
  double current_period = 0.0;                                  // [s], 0 = constant current
};

struct IntegratorParameters {
  std::string scheme;     // dormand_prince5 (Table 7: ode5), rk4, heun2 or euler
  double step = kUnset;   // fixed step [s] (Table 7: 1e-4)
};

struct ModelParameters {
  std::string urdf;
  std::vector<std::string> actuated_joints;   // order of the effort command
  std::vector<std::string> fingertip_frames;  // D-H frame 9 of each finger (sphere centres)
  std::vector<std::string> fingertip_sensor_frames;  // frames the fingertip wrenches are expressed in
  double fingertip_radius = kUnset;  // [m]
  std::vector<HydroBodyParameters> hydro_bodies;
  ObjectParameters object;
  ActuatorParameters actuators;
  EnvironmentParameters environment;
  ContactParameters contact;
  IntegratorParameters integrator;
};

// One active contact with its forces, for ground truth and the fingertip sensors.
struct ContactReport {
  ContactKind kind = ContactKind::kLateral;
  std::string body_a;
  std::string body_b;
  Eigen::Vector3d point_a = Eigen::Vector3d::Zero();
  Eigen::Vector3d point_b = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  double penetration = 0.0;
  double normal_force = 0.0;
  Eigen::Vector3d tangential_force = Eigen::Vector3d::Zero();
  Eigen::Vector3d force = Eigen::Vector3d::Zero();  // on body a
  Eigen::Vector3d sliding_velocity = Eigen::Vector3d::Zero();
};

// Everything one evaluation of the dynamics at the current state gives.
struct Evaluation {
  VectorX acceleration;                            // robot dv/dt
  Vector6 object_acceleration = Vector6::Zero();   // object dv/dt (object frame)
  std::vector<ContactReport> contacts;             // active contacts
  Eigen::MatrixXd fingertip_wrenches;              // rows: [f, tau] of each fingertip in its sensor frame
};

class Multibody {
 public:
  explicit Multibody(const ModelParameters& parameters);
  ~Multibody();
  Multibody(const Multibody&) = delete;
  Multibody& operator=(const Multibody&) = delete;

  int nq() const;
  int nv() const;
  int num_actuated() const;
  int num_thrusters() const;
  std::vector<std::string> frame_names() const;

  // State. Robot q: [x y z qx qy qz qw, joints...] (Pinocchio), v: [v_body, w_body, joint rates].
  // Object pose: [x y z qx qy qz qw] in world, twist [v, w] in the object's frame.
  void set_state(const VectorX& q, const VectorX& v, const VectorX& object_q, const VectorX& object_v);
  VectorX q() const;
  VectorX v() const;
  VectorX object_q() const;
  VectorX object_v() const;
  VectorX bristles() const;
  void set_bristles(const VectorX& bristles);
  double time() const;
  void set_time(double t);

  // Commands (zero-order hold): thrusts [N] per thruster, efforts [N m] per actuated joint.
  void set_commands(const VectorX& thrust, const VectorX& effort);
  void set_actuator_state(const VectorX& thrust, const VectorX& effort);
  VectorX applied_thrust() const;
  VectorX applied_effort() const;
  Eigen::MatrixXd propeller_matrix() const;  // H of eq 37, 6 x n

  void step(int steps);

  // Evaluations at the current state (no integration).
  VectorX state_derivative();                   // d/dt [q, v, object_q, object_v, bristles]
  VectorX acceleration();                       // robot dv/dt
  VectorX object_acceleration();                // object dv/dt (object frame)
  Eigen::MatrixXd mass_matrix();                // M_RB + armature + sum J^T M_A J
  std::vector<ContactReport> contacts();        // active contacts
  Evaluation evaluation();                      // contacts, fingertip wrenches and accelerations at once
  Eigen::MatrixXd fingertip_wrenches();         // rows: [f, tau] of each fingertip in its sensor frame
  Eigen::Matrix4d frame_placement(const std::string& frame);  // world placement of a model frame
  // World placements of several frames ("object" included) from one forward kinematics.
  std::vector<Eigen::Matrix4d> frame_placements(const std::vector<std::string>& frames);
  Eigen::Matrix<double, 6, 1> frame_velocity(const std::string& frame);  // [v, w] in world axes
  double kinetic_energy();                      // 1/2 v^T (M_RB + armature + M_A) v, robot only

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace iauv
