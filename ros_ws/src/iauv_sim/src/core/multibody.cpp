#include "multibody.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <pinocchio/algorithm/aba.hpp>
#include <pinocchio/algorithm/crba.hpp>
#include <pinocchio/algorithm/frames.hpp>
#include <pinocchio/algorithm/jacobian.hpp>
#include <pinocchio/algorithm/kinematics.hpp>
#include <pinocchio/algorithm/rnea.hpp>
#include <pinocchio/multibody.hpp>
#include <limits>
#include <pinocchio/parsers/urdf.hpp>
#include <stdexcept>

#include "integrator.hpp"

namespace iauv {

namespace pin = pinocchio;
using Force = pin::Force;
using Motion = pin::Motion;
using SE3 = pin::SE3;
using ForceVector = PINOCCHIO_ALIGNED_STD_VECTOR(Force);

namespace {

SE3 to_se3(const Matrix4& m) { return SE3(Matrix3(m.topLeftCorner<3, 3>()), Vector3(m.topRightCorner<3, 1>())); }

Matrix4 to_matrix(const SE3& p) { return p.toHomogeneousMatrix(); }

Matrix3 rotation_of(const VectorX& q7, int offset) {
  Eigen::Quaterniond quaternion(q7[offset + 6], q7[offset + 3], q7[offset + 4], q7[offset + 5]);
  return quaternion.normalized().toRotationMatrix();
}

// Configuration rate of a free-flyer [p, q(x, y, z, w)] with body twist [v, w]:
// dp/dt = R v, dq/dt = 1/2 q (x) (0, w) (eq 1 with unit quaternions instead of Euler angles).
void free_flyer_rate(const VectorX& q, int qo, const VectorX& v, int vo, VectorX& qdot, int out) {
  const Eigen::Quaterniond quaternion(q[qo + 6], q[qo + 3], q[qo + 4], q[qo + 5]);
  const Eigen::Quaterniond unit = quaternion.normalized();
  qdot.segment<3>(out) = unit.toRotationMatrix() * v.segment<3>(vo);
  const Eigen::Quaterniond omega(0.0, v[vo + 3], v[vo + 4], v[vo + 5]);
  const Eigen::Quaterniond rate = unit * omega;
  qdot[out + 3] = 0.5 * rate.x();
  qdot[out + 4] = 0.5 * rate.y();
  qdot[out + 5] = 0.5 * rate.z();
  qdot[out + 6] = 0.5 * rate.w();
}

void normalise_quaternion(VectorX& x, int offset) { x.segment<4>(offset + 3).normalize(); }

double clamp(double value, double limit) { return std::max(-limit, std::min(limit, value)); }

}  // namespace

struct HydroBody {
  HydroBodyParameters parameters;
  pin::JointIndex joint = 0;
  SE3 placement = SE3::Identity();  // joint frame -> hydrodynamic frame
  // M_A = diag(a_iso I3, A_rot) + diag(remainder, 0): the first part is a rigid-body inertia folded
  // into the CRBA model, the translational remainder (rank <= 2) is added with the Jacobian rows.
  Vector3 sqrt_remainder = Vector3::Zero();
  std::vector<int> support;  // velocity indices moving this body
};

struct Fingertip {
  std::string name;
  pin::JointIndex joint = 0;
  SE3 centre = SE3::Identity();  // joint frame -> D-H frame 9 (sphere centre)
  SE3 sensor = SE3::Identity();  // joint frame -> sensor frame (finger_N_tip)
};

struct Multibody::Impl {
  ModelParameters parameters;
  pin::Model model;
  pin::Data data;
  pin::Model added_mass_model;  // the robot with the representable part of M_A added to its inertias
  pin::Data added_mass_data;
  pin::Model object_model;
  pin::Data object_data;
  std::vector<HydroBody> bodies;
  std::vector<Fingertip> tips;
  std::vector<int> actuated_v;
  std::vector<int> actuated_q;
  ButcherTableau tableau;
  Eigen::MatrixXd propeller;  // H, 6 x n (eq 37)
  int nq = 0, nv = 0, n_pairs = 0, nx = 0;
  int iq = 0, iv = 0, ioq = 0, iov = 0, iz = 0;
  VectorX x;
  double t = 0.0;
  VectorX thrust_command, effort_command, thrust, effort;
  ForceVector fext, object_fext;
  Eigen::MatrixXd mass;
  std::vector<Eigen::Vector2d> rim_directions;  // unit circle, for the object's rims
  Eigen::LLT<Eigen::MatrixXd> llt;
  std::vector<VectorX> stages;
  VectorX stage_state, zero_nv, q_unit, object_q_unit, tau, row, velocity, acceleration;
  Vector6 zero6 = Vector6::Zero();

  static void validate(const ModelParameters& p) {
    const double inf = std::numeric_limits<double>::infinity();
    validate_contact_parameters(p.contact);
    require_in_range("water_density", p.environment.water_density, 0.0, inf, true);
    require_in_range("gravity", p.environment.gravity, 0.0, inf, true);
    require_in_range("floor_z", p.environment.floor_z, -inf, inf);
    require_in_range("current_period", p.environment.current_period, 0.0, inf);
    require_in_range("integration step", p.integrator.step, 0.0, 0.01, true);
    require_in_range("max_thrust", p.actuators.max_thrust, 0.0, inf, true);
    require_in_range("thrust_rate_limit", p.actuators.thrust_rate_limit, 0.0, inf, true);
    if (!p.fingertip_frames.empty()) require_in_range("fingertip_radius", p.fingertip_radius, 0.0, inf, true);
    if (p.object.enabled) {
      require_in_range("object radius", p.object.radius, 0.0, inf, true);
      require_in_range("object half length", p.object.half_length, 0.0, inf);
      require_in_range("object mass", p.object.mass, 0.0, inf, true);
      require_in_range("object volume", p.object.volume, 0.0, inf);
      for (int k = 0; k < 3; ++k) require_in_range("object inertia", p.object.inertia[k], 0.0, inf, true);
    }
    if (!p.environment.current.allFinite() || !p.environment.current_amplitude.allFinite()) {
      throw std::invalid_argument("the current must be finite");
    }
  }

  explicit Impl(const ModelParameters& p) : parameters(p) {
    validate(p);
    pin::urdf::buildModelFromXML(p.urdf, pin::JointModelFreeFlyer(), model);
    const double g = p.environment.gravity_enabled ? p.environment.gravity : 0.0;
    model.gravity.linear(Vector3(0.0, 0.0, -g));
    nq = model.nq;
    nv = model.nv;
    // Actuated joints and their drives.
    if (p.actuators.effort_limit.size() != static_cast<int>(p.actuated_joints.size()) ||
        p.actuators.effort_rate_limit.size() != static_cast<int>(p.actuated_joints.size()) ||
        p.actuators.joint_damping.size() != static_cast<int>(p.actuated_joints.size()) ||
        p.actuators.armature.size() != static_cast<int>(p.actuated_joints.size()) ||
        p.actuators.stop_stiffness.size() != static_cast<int>(p.actuated_joints.size()) ||
        p.actuators.stop_damping.size() != static_cast<int>(p.actuated_joints.size())) {
      throw std::invalid_argument(
          "actuator limits, damping, armature and end stops need one value per actuated joint");
    }
    for (std::size_t i = 0; i < p.actuated_joints.size(); ++i) {
      if (!model.existJointName(p.actuated_joints[i])) {
        throw std::invalid_argument("unknown actuated joint '" + p.actuated_joints[i] + "'");
      }
      const pin::JointIndex joint = model.getJointId(p.actuated_joints[i]);
      if (model.nvs[joint] != 1) throw std::invalid_argument("actuated joints must have one degree of freedom");
      actuated_v.push_back(model.idx_vs[joint]);
      actuated_q.push_back(model.idx_qs[joint]);
      model.armature[model.idx_vs[joint]] = p.actuators.armature[i];
    }
    data = pin::Data(model);
    // Hydrodynamic bodies.
    for (const auto& body : p.hydro_bodies) {
      if (!model.existBodyName(body.link)) throw std::invalid_argument("unknown hydrodynamic link '" + body.link + "'");
      const pin::Frame& frame = model.frames[model.getBodyId(body.link)];
      HydroBody hb;
      hb.parameters = body;
      hb.joint = frame.parentJoint;
      hb.placement = frame.placement * to_se3(body.origin);
      const Vector3 translational = body.added_mass.head<3>();
      const Vector3 rotational = body.added_mass.tail<3>();
      if ((body.added_mass.array() < 0.0).any()) throw std::invalid_argument("added masses must be >= 0");
      const double isotropic = translational.minCoeff();
      hb.sqrt_remainder = (translational.array() - isotropic).sqrt().matrix();
      for (pin::JointIndex j : model.supports[hb.joint]) {
        for (int k = 0; k < model.nvs[j]; ++k) hb.support.push_back(model.idx_vs[j] + k);
      }
      bodies.push_back(hb);
    }
    added_mass_model = model;
    for (const HydroBody& hb : bodies) {
      const pin::Inertia representable(hb.parameters.added_mass.head<3>().minCoeff(), Vector3::Zero(),
                                       Matrix3(hb.parameters.added_mass.tail<3>().asDiagonal()));
      added_mass_model.inertias[hb.joint] += hb.placement.act(representable);
    }
    added_mass_data = pin::Data(added_mass_model);
    for (int k = 0; k < p.contact.floor_rim_points; ++k) {
      const double angle = 2.0 * M_PI * k / p.contact.floor_rim_points;
      rim_directions.emplace_back(std::cos(angle), std::sin(angle));
    }
    // Fingertips.
    if (p.fingertip_frames.size() != p.fingertip_sensor_frames.size()) {
      throw std::invalid_argument("one sensor frame per fingertip frame");
    }
    for (std::size_t i = 0; i < p.fingertip_frames.size(); ++i) {
      for (const auto& name : {p.fingertip_frames[i], p.fingertip_sensor_frames[i]}) {
        if (!model.existFrame(name)) throw std::invalid_argument("unknown fingertip frame '" + name + "'");
      }
      const pin::Frame& centre = model.frames[model.getFrameId(p.fingertip_frames[i])];
      const pin::Frame& sensor = model.frames[model.getFrameId(p.fingertip_sensor_frames[i])];
      if (centre.parentJoint != sensor.parentJoint) {
        throw std::invalid_argument("a fingertip's sensor frame must be on the same body as its centre");
      }
      tips.push_back({p.fingertip_sensor_frames[i], centre.parentJoint, centre.placement, sensor.placement});
    }
    // The object: one free rigid body.
    object_model.addJoint(0, pin::JointModelFreeFlyer(), SE3::Identity(), "object_root");
    const ObjectParameters& o = p.object;
    object_model.appendBodyToJoint(
        1, pin::Inertia(o.mass, Vector3::Zero(), Matrix3(o.inertia.asDiagonal())), SE3::Identity());
    object_model.gravity.linear(Vector3(0.0, 0.0, -g));
    object_data = pin::Data(object_model);
    // Thrusters: H = [V_i; P_mi x V_i] (eq 37).
    const auto& a = p.actuators;
    if (a.thruster_positions.size() != a.thruster_directions.size()) {
      throw std::invalid_argument("one direction per thruster position");
    }
    propeller.resize(6, static_cast<int>(a.thruster_positions.size()));
    for (std::size_t i = 0; i < a.thruster_positions.size(); ++i) {
      const Vector3 direction = a.thruster_directions[i].normalized();
      propeller.col(static_cast<int>(i)) << direction, a.thruster_positions[i].cross(direction);
    }
    // State layout.
    n_pairs = 2 * static_cast<int>(tips.size()) + 1;
    iq = 0;
    iv = nq;
    ioq = nq + nv;
    iov = ioq + 7;
    iz = iov + 6;
    nx = iz + 3 * n_pairs;
    x = VectorX::Zero(nx);
    x.segment(iq, nq) = pin::neutral(model);
    x[ioq + 6] = 1.0;
    thrust_command = thrust = VectorX::Zero(propeller.cols());
    effort_command = effort = VectorX::Zero(static_cast<int>(actuated_v.size()));
    fext.assign(model.njoints, Force::Zero());
    object_fext.assign(object_model.njoints, Force::Zero());
    mass = Eigen::MatrixXd::Zero(nv, nv);
    row = VectorX::Zero(nv);
    llt = Eigen::LLT<Eigen::MatrixXd>(nv);
    tableau = butcher_tableau(p.integrator.scheme);
    if (!(p.integrator.step > 0.0)) throw std::invalid_argument("the integration step must be positive");
    stages.assign(tableau.b.size(), VectorX::Zero(nx));
    stage_state = VectorX::Zero(nx);
    zero_nv = VectorX::Zero(nv);
    tau = VectorX::Zero(nv);
  }

  void current_at(double time, Vector3& velocity, Vector3& acceleration) const {
    const auto& e = parameters.environment;
    velocity = e.current;
    acceleration.setZero();
    if (e.current_period > 0.0) {
      const double w = 2.0 * M_PI / e.current_period;
      velocity += e.current_amplitude * std::sin(w * time);
      acceleration = e.current_amplitude * (w * std::cos(w * time));
    }
  }

  // Hydrodynamic and hydrostatic generalized force of one body (eqs 5, 9), in its hydrodynamic frame:
  // tau_H = -M_A (a_bias - dv_c/dt) - C_A(nu_r) nu_r - D(nu_r) nu_r + rho V a_c + buoyancy,
  // nu_r = nu - [R^T v_c; 0]; the -M_A J ddq part of -M_A dnu_r/dt is in the mass matrix.
  Vector6 hydro_force(const HydroBody& b, const Vector3& current, const Vector3& current_rate) const {
    const auto& e = parameters.environment;
    const auto& p = b.parameters;
    const SE3 world_body = data.oMi[b.joint] * b.placement;
    const Matrix3 rt = world_body.rotation().transpose();
    Vector6 force = Vector6::Zero();
    if (e.hydrodynamics_enabled) {
      const Motion velocity = b.placement.actInv(data.v[b.joint]);
      const Vector3 current_body = rt * current;
      const Vector3 current_rate_body = rt * current_rate;
      Vector6 relative;
      relative << velocity.linear() - current_body, velocity.angular();
      if (e.added_mass_enabled) {
        const Motion bias = b.placement.actInv(data.a[b.joint]);
        Vector6 relative_bias;
        relative_bias << bias.linear() - (current_rate_body - velocity.angular().cross(current_body)), bias.angular();
        force -= p.added_mass.cwiseProduct(relative_bias);
        const Motion nu_r(relative.head<3>(), relative.tail<3>());
        const Force momentum(Vector6(p.added_mass.cwiseProduct(relative)));
        force -= nu_r.cross(momentum).toVector();  // C_A(nu_r) nu_r = nu_r x* (M_A nu_r)
      }
      force.head<3>() += e.water_density * p.volume * current_rate_body;  // Froude-Krylov
      force -= (p.linear_damping + p.quadratic_damping.cwiseProduct(relative.cwiseAbs())).cwiseProduct(relative);
    }
    if (e.buoyancy_enabled) {
      force.head<3>() += rt * Vector3(0.0, 0.0, e.water_density * p.volume * e.gravity);
    }
    return force;
  }

  // Velocity of the material point of robot joint body `joint` at world point `point`.
  Vector3 robot_point_velocity(pin::JointIndex joint, const Vector3& point) const {
    const SE3& placement = data.oMi[joint];
    const Motion& v = data.v[joint];
    const Vector3 local = placement.actInv(point);
    return placement.rotation() * (v.linear() + v.angular().cross(local));
  }

  void apply_robot_force(pin::JointIndex joint, const Vector3& force, const Vector3& point) {
    fext[joint] += data.oMi[joint].actInv(Force(force, point.cross(force)));
  }

  // Contact forces on robot and object for state xs; bristle rates into xdot; optional report.
  void contact_forces(const VectorX& xs, VectorX& xdot, const SE3& object_pose, Evaluation* report) {
    const ContactParameters& cp = parameters.contact;
    const ObjectParameters& o = parameters.object;
    const double z_floor = parameters.environment.floor_z;
    const Vector6 object_v = xs.segment<6>(iov);
    const Matrix3& rc = object_pose.rotation();
    const Vector3& cm = object_pose.translation();
    const Vector3 object_linear = rc * object_v.head<3>();
    const Vector3 object_angular = rc * object_v.tail<3>();
    const int n_tips = static_cast<int>(tips.size());
    auto object_point_velocity = [&](const Vector3& point) {
      return Vector3(object_linear + object_angular.cross(point - cm));
    };
    auto resolve = [&](int pair, const ContactGeometry& geometry, const Vector3& sliding, const std::string& a,
                       const std::string& b) -> Vector3 {
      const Vector3 bristle = xs.segment<3>(iz + 3 * pair);
      if (!geometry.active) {
        xdot.segment<3>(iz + 3 * pair) = released_bristle_rate(bristle, cp);
        return Vector3::Zero();
      }
      const double sn = sliding.dot(geometry.normal);
      const Vector3 st = sliding - sn * geometry.normal;
      const double fn = normal_force(geometry.distance, sn, cp);
      const FrictionResult friction = lugre_friction(bristle, st, geometry.normal, fn, cp);
      xdot.segment<3>(iz + 3 * pair) = friction.bristle_rate;
      const Vector3 total = fn * geometry.normal + friction.force;
      if (report != nullptr) {
        ContactReport c;
        c.kind = geometry.kind;
        c.body_a = a;
        c.body_b = b;
        c.point_a = geometry.point_a;
        c.point_b = geometry.point_b;
        c.normal = geometry.normal;
        c.penetration = -geometry.distance;
        c.normal_force = fn;
        c.tangential_force = friction.force;
        c.force = total;
        c.sliding_velocity = st;
        report->contacts.push_back(c);
      }
      return total;
    };
    if (report != nullptr) report->fingertip_wrenches = Eigen::MatrixXd::Zero(n_tips, 6);
    for (int i = 0; i < n_tips; ++i) {
      const Fingertip& tip = tips[static_cast<std::size_t>(i)];
      const SE3 centre = data.oMi[tip.joint] * tip.centre;
      const Vector3 o9 = centre.translation();
      const Vector3 x9 = centre.rotation().col(0);
      // Fingertip against the object.
      ContactGeometry with_object;
      if (o.enabled) {
        with_object = fingertip_cylinder_geometry(o9, x9, cm, rc, o.radius, o.half_length,
                                                  parameters.fingertip_radius);
      }
      const Vector3 p1 = with_object.point_b;
      const Vector3 s1 = with_object.active ? Vector3(robot_point_velocity(tip.joint, p1) - object_point_velocity(p1))
                                            : Vector3::Zero();
      const Vector3 f1 = resolve(i, with_object, s1, tip.name, "object");
      // Fingertip against the floor.
      const ContactGeometry with_floor = sphere_floor_geometry(o9, parameters.fingertip_radius, z_floor);
      const Vector3 p2 = with_floor.point_b;
      const Vector3 s2 = with_floor.active ? robot_point_velocity(tip.joint, p2) : Vector3::Zero();
      const Vector3 f2 = resolve(n_tips + 1 + i, with_floor, s2, tip.name, "sea_floor");
      if (with_object.active) {
        apply_robot_force(tip.joint, f1, p1);
        object_fext[1] += object_pose.actInv(Force(Vector3(-f1), Vector3(p1.cross(-f1))));
      }
      if (with_floor.active) apply_robot_force(tip.joint, f2, p2);
      if (report != nullptr) {
        const SE3 sensor = data.oMi[tip.joint] * tip.sensor;
        const Matrix3 rt = sensor.rotation().transpose();
        Vector3 f = Vector3::Zero(), torque = Vector3::Zero();
        if (with_object.active) {
          f += f1;
          torque += (p1 - sensor.translation()).cross(f1);
        }
        if (with_floor.active) {
          f += f2;
          torque += (p2 - sensor.translation()).cross(f2);
        }
        report->fingertip_wrenches.row(i) << (rt * f).transpose(), (rt * torque).transpose();
      }
    }
    // Object against the floor.
    ContactGeometry floor;
    if (o.enabled) floor = cylinder_floor_geometry(cm, rc, o.radius, o.half_length, z_floor, rim_directions);
    const Vector3 sliding = floor.active ? object_point_velocity(floor.point_b) : Vector3::Zero();
    const Vector3 f = resolve(n_tips, floor, sliding, "object", "sea_floor");
    if (floor.active) {
      const Vector3& p = floor.point_b;
      object_fext[1] += object_pose.actInv(Force(f, p.cross(f)));
    }
  }

  // dx/dt at (time, xs); fills report when given.
  void evaluate(double time, const VectorX& xs, VectorX& xdot, Evaluation* report) {
    const auto& e = parameters.environment;
    q_unit = xs.segment(iq, nq);
    normalise_quaternion(q_unit, 0);
    velocity = xs.segment(iv, nv);
    object_q_unit = xs.segment<7>(ioq);
    normalise_quaternion(object_q_unit, 0);
    const Vector6 object_v = xs.segment<6>(iov);
    pin::forwardKinematics(model, data, q_unit, velocity, zero_nv);
    for (auto& f : fext) f.setZero();
    for (auto& f : object_fext) f.setZero();
    xdot.setZero(nx);
    // Hydrodynamics and hydrostatics of the robot's bodies.
    Vector3 current, current_rate;
    current_at(time, current, current_rate);
    if (e.hydrodynamics_enabled || e.buoyancy_enabled) {
      for (const HydroBody& b : bodies) fext[b.joint] += b.placement.act(Force(hydro_force(b, current, current_rate)));
    }
    // The object: gravity and buoyancy only (paper, "Task description").
    const SE3 object_pose(rotation_of(object_q_unit, 0), object_q_unit.head<3>());
    if (parameters.object.enabled && e.buoyancy_enabled) {
      const Vector3 up(0.0, 0.0, e.water_density * parameters.object.volume * e.gravity);
      object_fext[1] += Force(Vector3(object_pose.rotation().transpose() * up), Vector3::Zero());
    }
    if (e.contacts_enabled) {
      contact_forces(xs, xdot, object_pose, report);
    } else {
      for (int pair = 0; pair < n_pairs; ++pair) {
        xdot.segment<3>(iz + 3 * pair) = released_bristle_rate(xs.segment<3>(iz + 3 * pair), parameters.contact);
      }
      if (report != nullptr) report->fingertip_wrenches = Eigen::MatrixXd::Zero(static_cast<int>(tips.size()), 6);
    }
    // Robot: M(q) ddq = tau_actuators - (C(q, v) v + g(q) - sum J^T f_ext)  (eqs 4, 8, 10).
    pin::rnea(model, data, q_unit, velocity, zero_nv, fext);
    tau = -data.tau;
    tau.head<6>() += propeller * thrust;
    const auto& actuators = parameters.actuators;
    for (std::size_t i = 0; i < actuated_v.size(); ++i) {
      const int k = static_cast<int>(i);
      const int index = actuated_v[i];
      const double position = q_unit[actuated_q[i]];
      double drive = effort[k] - actuators.joint_damping[k] * velocity[index];
      const double lower = model.lowerPositionLimit[actuated_q[i]];
      const double upper = model.upperPositionLimit[actuated_q[i]];
      if (position > upper) drive -= actuators.stop_stiffness[k] * (position - upper) + actuators.stop_damping[k] * velocity[index];
      if (position < lower) drive -= actuators.stop_stiffness[k] * (position - lower) + actuators.stop_damping[k] * velocity[index];
      tau[index] += drive;
    }
    assemble_mass_matrix(q_unit);
    llt.compute(mass);
    acceleration = llt.solve(tau);
    free_flyer_rate(xs, iq, xs, iv, xdot, iq);
    for (pin::JointIndex j = 2; j < static_cast<pin::JointIndex>(model.njoints); ++j) {
      xdot.segment(iq + model.idx_qs[j], model.nqs[j]) = velocity.segment(model.idx_vs[j], model.nvs[j]);
    }
    xdot.segment(iv, nv) = acceleration;
    // Object.
    Vector6 object_acceleration = Vector6::Zero();
    if (parameters.object.enabled) {
      pin::aba(object_model, object_data, object_q_unit, object_v, zero6, object_fext);
      object_acceleration = object_data.ddq;
      free_flyer_rate(xs, ioq, xs, iov, xdot, ioq);
      xdot.segment<6>(iov) = object_acceleration;
    }
    if (report != nullptr) {
      report->acceleration = acceleration;
      report->object_acceleration = object_acceleration;
    }
  }

  // M = M_RB(q) + armature + sum_i J_i^T M_A,i J_i (added mass in the mass matrix, not lagged).
  // CRBA of the model whose inertias carry the rigid-body-like part of each M_A, plus the rank <= 2
  // translational remainder of each body from the rows of its Jacobian at the hydrodynamic origin.
  void assemble_mass_matrix(const VectorX& q_now) {
    const auto& e = parameters.environment;
    if (!(e.hydrodynamics_enabled && e.added_mass_enabled)) {
      pin::crba(model, data, q_now, pin::Convention::WORLD);
      mass = data.M;
      mass.triangularView<Eigen::StrictlyLower>() = mass.transpose().triangularView<Eigen::StrictlyLower>();
      return;
    }
    pin::crba(added_mass_model, added_mass_data, q_now, pin::Convention::WORLD);
    mass = added_mass_data.M;
    mass.triangularView<Eigen::StrictlyLower>() = mass.transpose().triangularView<Eigen::StrictlyLower>();
    const auto& jacobian = added_mass_data.J;  // world-frame motion subspaces, filled by crba (WORLD)
    for (const HydroBody& b : bodies) {
      const SE3 world_body = added_mass_data.oMi[b.joint] * b.placement;
      const Vector3& origin = world_body.translation();
      for (int axis = 0; axis < 3; ++axis) {
        const double weight = b.sqrt_remainder[axis];
        if (weight == 0.0) continue;
        const Vector3 direction = world_body.rotation().col(axis);
        const Vector3 moment = origin.cross(direction);
        for (int index : b.support) {
          row[index] = weight * (direction.dot(jacobian.col(index).head<3>()) + moment.dot(jacobian.col(index).tail<3>()));
        }
        for (int i : b.support) {
          for (int j : b.support) mass(i, j) += row[i] * row[j];
        }
      }
    }
  }

  void update_actuators(double dt) {
    const auto& a = parameters.actuators;
    for (int i = 0; i < thrust.size(); ++i) {
      const double target = clamp(thrust_command[i], a.max_thrust);
      thrust[i] += clamp(target - thrust[i], a.thrust_rate_limit * dt);
    }
    for (int i = 0; i < effort.size(); ++i) {
      const double target = clamp(effort_command[i], a.effort_limit[i]);
      effort[i] += clamp(target - effort[i], a.effort_rate_limit[i] * dt);
    }
  }

  void step_once() {
    const double dt = parameters.integrator.step;
    update_actuators(dt);
    const std::size_t s = tableau.b.size();
    for (std::size_t i = 0; i < s; ++i) {
      stage_state = x;
      for (std::size_t j = 0; j < i; ++j) {
        const double a = tableau.a[i][j];
        if (a != 0.0) stage_state.noalias() += (dt * a) * stages[j];
      }
      evaluate(t + tableau.c[i] * dt, stage_state, stages[i], nullptr);
    }
    for (std::size_t i = 0; i < s; ++i) {
      if (tableau.b[i] != 0.0) x.noalias() += (dt * tableau.b[i]) * stages[i];
    }
    normalise_quaternion(x, iq);
    normalise_quaternion(x, ioq);
    t += dt;
  }

  Evaluation evaluate_now() {
    Evaluation report;
    VectorX xdot(nx);
    evaluate(t, x, xdot, &report);
    return report;
  }
};

Multibody::Multibody(const ModelParameters& parameters) : impl_(std::make_unique<Impl>(parameters)) {}
Multibody::~Multibody() = default;

int Multibody::nq() const { return impl_->nq; }
int Multibody::nv() const { return impl_->nv; }
int Multibody::num_actuated() const { return static_cast<int>(impl_->actuated_v.size()); }
int Multibody::num_thrusters() const { return static_cast<int>(impl_->propeller.cols()); }

std::vector<std::string> Multibody::frame_names() const {
  std::vector<std::string> names;
  for (const auto& frame : impl_->model.frames) names.push_back(frame.name);
  return names;
}

void Multibody::set_state(const VectorX& q, const VectorX& v, const VectorX& object_q, const VectorX& object_v) {
  Impl& m = *impl_;
  if (q.size() != m.nq || v.size() != m.nv || object_q.size() != 7 || object_v.size() != 6) {
    throw std::invalid_argument("state sizes: q " + std::to_string(m.nq) + ", v " + std::to_string(m.nv) +
                                ", object pose 7, object twist 6");
  }
  if (!q.allFinite() || !v.allFinite() || !object_q.allFinite() || !object_v.allFinite()) {
    throw std::invalid_argument("the state must be finite");
  }
  m.x.segment(m.iq, m.nq) = q;
  m.x.segment(m.iv, m.nv) = v;
  m.x.segment<7>(m.ioq) = object_q;
  m.x.segment<6>(m.iov) = object_v;
  normalise_quaternion(m.x, m.iq);
  normalise_quaternion(m.x, m.ioq);
}

VectorX Multibody::q() const { return impl_->x.segment(impl_->iq, impl_->nq); }
VectorX Multibody::v() const { return impl_->x.segment(impl_->iv, impl_->nv); }
VectorX Multibody::object_q() const { return impl_->x.segment<7>(impl_->ioq); }
VectorX Multibody::object_v() const { return impl_->x.segment<6>(impl_->iov); }
VectorX Multibody::bristles() const { return impl_->x.segment(impl_->iz, 3 * impl_->n_pairs); }

void Multibody::set_bristles(const VectorX& bristles) {
  if (bristles.size() != 3 * impl_->n_pairs) throw std::invalid_argument("bristle state size");
  impl_->x.segment(impl_->iz, 3 * impl_->n_pairs) = bristles;
}

double Multibody::time() const { return impl_->t; }
void Multibody::set_time(double t) { impl_->t = t; }

void Multibody::set_commands(const VectorX& thrust, const VectorX& effort) {
  Impl& m = *impl_;
  if (thrust.size() != m.thrust.size() || effort.size() != m.effort.size()) {
    throw std::invalid_argument("commands: " + std::to_string(m.thrust.size()) + " thrusts and " +
                                std::to_string(m.effort.size()) + " efforts");
  }
  if (!thrust.allFinite() || !effort.allFinite()) throw std::invalid_argument("commands must be finite");
  m.thrust_command = thrust;
  m.effort_command = effort;
}

void Multibody::set_actuator_state(const VectorX& thrust, const VectorX& effort) {
  Impl& m = *impl_;
  if (thrust.size() != m.thrust.size() || effort.size() != m.effort.size()) {
    throw std::invalid_argument("actuator state sizes");
  }
  m.thrust = thrust;
  m.effort = effort;
}

VectorX Multibody::applied_thrust() const { return impl_->thrust; }
VectorX Multibody::applied_effort() const { return impl_->effort; }
Eigen::MatrixXd Multibody::propeller_matrix() const { return impl_->propeller; }

void Multibody::step(int steps) {
  for (int i = 0; i < steps; ++i) impl_->step_once();
}

VectorX Multibody::state_derivative() {
  VectorX xdot(impl_->nx);
  impl_->evaluate(impl_->t, impl_->x, xdot, nullptr);
  return xdot;
}

VectorX Multibody::acceleration() { return impl_->evaluate_now().acceleration; }
VectorX Multibody::object_acceleration() { return impl_->evaluate_now().object_acceleration; }

Eigen::MatrixXd Multibody::mass_matrix() {
  Impl& m = *impl_;
  VectorX q_now = m.x.segment(m.iq, m.nq);
  normalise_quaternion(q_now, 0);
  m.assemble_mass_matrix(q_now);
  return m.mass;
}

std::vector<ContactReport> Multibody::contacts() { return impl_->evaluate_now().contacts; }
Evaluation Multibody::evaluation() { return impl_->evaluate_now(); }
Eigen::MatrixXd Multibody::fingertip_wrenches() { return impl_->evaluate_now().fingertip_wrenches; }

Eigen::Matrix4d Multibody::frame_placement(const std::string& frame) {
  Impl& m = *impl_;
  if (frame == "object") {
    VectorX object = m.x.segment<7>(m.ioq);
    return to_matrix(SE3(rotation_of(object, 0), object.head<3>()));
  }
  if (!m.model.existFrame(frame)) throw std::invalid_argument("unknown frame '" + frame + "'");
  VectorX q_now = m.x.segment(m.iq, m.nq);
  normalise_quaternion(q_now, 0);
  pin::forwardKinematics(m.model, m.data, q_now);
  return to_matrix(pin::updateFramePlacement(m.model, m.data, m.model.getFrameId(frame)));
}

std::vector<Eigen::Matrix4d> Multibody::frame_placements(const std::vector<std::string>& frames) {
  Impl& m = *impl_;
  VectorX q_now = m.x.segment(m.iq, m.nq);
  normalise_quaternion(q_now, 0);
  pin::framesForwardKinematics(m.model, m.data, q_now);
  std::vector<Eigen::Matrix4d> placements;
  placements.reserve(frames.size());
  for (const std::string& frame : frames) {
    if (frame == "object") {
      VectorX object = m.x.segment<7>(m.ioq);
      placements.push_back(to_matrix(SE3(rotation_of(object, 0), object.head<3>())));
    } else if (m.model.existFrame(frame)) {
      placements.push_back(to_matrix(m.data.oMf[m.model.getFrameId(frame)]));
    } else {
      throw std::invalid_argument("unknown frame '" + frame + "'");
    }
  }
  return placements;
}

Eigen::Matrix<double, 6, 1> Multibody::frame_velocity(const std::string& frame) {
  Impl& m = *impl_;
  if (!m.model.existFrame(frame)) throw std::invalid_argument("unknown frame '" + frame + "'");
  VectorX q_now = m.x.segment(m.iq, m.nq);
  normalise_quaternion(q_now, 0);
  const VectorX velocity = m.x.segment(m.iv, m.nv);
  pin::forwardKinematics(m.model, m.data, q_now, velocity);
  const pin::FrameIndex id = m.model.getFrameId(frame);
  pin::updateFramePlacement(m.model, m.data, id);
  return pin::getFrameVelocity(m.model, m.data, id, pin::LOCAL_WORLD_ALIGNED).toVector();
}

double Multibody::kinetic_energy() {
  const Eigen::MatrixXd mass = mass_matrix();
  const VectorX velocity = v();
  return 0.5 * velocity.dot(mass * velocity);
}

}  // namespace iauv
