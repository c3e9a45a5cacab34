// Python bindings of the compiled core: iauv_sim.physics._core.
#include <pybind11/eigen.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>

#include "contact.hpp"
#include "integrator.hpp"
#include "multibody.hpp"

namespace py = pybind11;
using namespace iauv;

PYBIND11_MODULE(_core, m) {
  m.doc() = "Compiled multibody core of the I-AUV simulator (Pinocchio C++); see iauv_sim.physics.model.";

  py::enum_<ContactKind>(m, "ContactKind")
      .value("LATERAL", ContactKind::kLateral)
      .value("EDGE", ContactKind::kEdge)
      .value("BASE", ContactKind::kBase)
      .value("FLOOR_BASE", ContactKind::kFloorBase)
      .value("FLOOR_EDGE", ContactKind::kFloorEdge)
      .value("FLOOR_SPHERE", ContactKind::kFloorSphere);

  py::class_<ContactParameters>(m, "ContactParameters")
      .def(py::init<>())
      .def_readwrite("stiffness", &ContactParameters::stiffness)
      .def_readwrite("damping", &ContactParameters::damping)
      .def_readwrite("static_friction", &ContactParameters::static_friction)
      .def_readwrite("kinetic_friction", &ContactParameters::kinetic_friction)
      .def_readwrite("friction_curve", &ContactParameters::friction_curve)
      .def_readwrite("bristle_stiffness", &ContactParameters::bristle_stiffness)
      .def_readwrite("bristle_damping", &ContactParameters::bristle_damping)
      .def_readwrite("minimum_friction_force", &ContactParameters::minimum_friction_force)
      .def_readwrite("bristle_release_time", &ContactParameters::bristle_release_time)
      .def_readwrite("maximum_bristle_rate", &ContactParameters::maximum_bristle_rate)
      .def_readwrite("bristle_damping_velocity", &ContactParameters::bristle_damping_velocity)
      .def_readwrite("floor_rim_points", &ContactParameters::floor_rim_points);

  py::class_<HydroBodyParameters>(m, "HydroBodyParameters")
      .def(py::init<>())
      .def_readwrite("name", &HydroBodyParameters::name)
      .def_readwrite("link", &HydroBodyParameters::link)
      .def_readwrite("origin", &HydroBodyParameters::origin)
      .def_readwrite("added_mass", &HydroBodyParameters::added_mass)
      .def_readwrite("linear_damping", &HydroBodyParameters::linear_damping)
      .def_readwrite("quadratic_damping", &HydroBodyParameters::quadratic_damping)
      .def_readwrite("volume", &HydroBodyParameters::volume);

  py::class_<ObjectParameters>(m, "ObjectParameters")
      .def(py::init<>())
      .def_readwrite("enabled", &ObjectParameters::enabled)
      .def_readwrite("radius", &ObjectParameters::radius)
      .def_readwrite("half_length", &ObjectParameters::half_length)
      .def_readwrite("mass", &ObjectParameters::mass)
      .def_readwrite("inertia", &ObjectParameters::inertia)
      .def_readwrite("volume", &ObjectParameters::volume);

  py::class_<ActuatorParameters>(m, "ActuatorParameters")
      .def(py::init<>())
      .def_readwrite("thruster_positions", &ActuatorParameters::thruster_positions)
      .def_readwrite("thruster_directions", &ActuatorParameters::thruster_directions)
      .def_readwrite("max_thrust", &ActuatorParameters::max_thrust)
      .def_readwrite("thrust_rate_limit", &ActuatorParameters::thrust_rate_limit)
      .def_readwrite("effort_limit", &ActuatorParameters::effort_limit)
      .def_readwrite("effort_rate_limit", &ActuatorParameters::effort_rate_limit)
      .def_readwrite("joint_damping", &ActuatorParameters::joint_damping)
      .def_readwrite("armature", &ActuatorParameters::armature)
      .def_readwrite("stop_stiffness", &ActuatorParameters::stop_stiffness)
      .def_readwrite("stop_damping", &ActuatorParameters::stop_damping);

  py::class_<EnvironmentParameters>(m, "EnvironmentParameters")
      .def(py::init<>())
      .def_readwrite("water_density", &EnvironmentParameters::water_density)
      .def_readwrite("gravity", &EnvironmentParameters::gravity)
      .def_readwrite("gravity_enabled", &EnvironmentParameters::gravity_enabled)
      .def_readwrite("buoyancy_enabled", &EnvironmentParameters::buoyancy_enabled)
      .def_readwrite("hydrodynamics_enabled", &EnvironmentParameters::hydrodynamics_enabled)
      .def_readwrite("added_mass_enabled", &EnvironmentParameters::added_mass_enabled)
      .def_readwrite("contacts_enabled", &EnvironmentParameters::contacts_enabled)
      .def_readwrite("floor_z", &EnvironmentParameters::floor_z)
      .def_readwrite("current", &EnvironmentParameters::current)
      .def_readwrite("current_amplitude", &EnvironmentParameters::current_amplitude)
      .def_readwrite("current_period", &EnvironmentParameters::current_period);

  py::class_<IntegratorParameters>(m, "IntegratorParameters")
      .def(py::init<>())
      .def_readwrite("scheme", &IntegratorParameters::scheme)
      .def_readwrite("step", &IntegratorParameters::step);

  py::class_<ModelParameters>(m, "ModelParameters")
      .def(py::init<>())
      .def_readwrite("urdf", &ModelParameters::urdf)
      .def_readwrite("actuated_joints", &ModelParameters::actuated_joints)
      .def_readwrite("fingertip_frames", &ModelParameters::fingertip_frames)
      .def_readwrite("fingertip_sensor_frames", &ModelParameters::fingertip_sensor_frames)
      .def_readwrite("fingertip_radius", &ModelParameters::fingertip_radius)
      .def_readwrite("hydro_bodies", &ModelParameters::hydro_bodies)
      .def_readwrite("object", &ModelParameters::object)
      .def_readwrite("actuators", &ModelParameters::actuators)
      .def_readwrite("environment", &ModelParameters::environment)
      .def_readwrite("contact", &ModelParameters::contact)
      .def_readwrite("integrator", &ModelParameters::integrator);

  py::class_<ContactGeometry>(m, "ContactGeometry")
      .def_readonly("active", &ContactGeometry::active)
      .def_readonly("kind", &ContactGeometry::kind)
      .def_readonly("distance", &ContactGeometry::distance)
      .def_readonly("normal", &ContactGeometry::normal)
      .def_readonly("point_a", &ContactGeometry::point_a)
      .def_readonly("point_b", &ContactGeometry::point_b);

  py::class_<FrictionResult>(m, "FrictionResult")
      .def_readonly("force", &FrictionResult::force)
      .def_readonly("bristle_rate", &FrictionResult::bristle_rate);

  py::class_<ContactReport>(m, "ContactReport")
      .def_readonly("kind", &ContactReport::kind)
      .def_readonly("body_a", &ContactReport::body_a)
      .def_readonly("body_b", &ContactReport::body_b)
      .def_readonly("point_a", &ContactReport::point_a)
      .def_readonly("point_b", &ContactReport::point_b)
      .def_readonly("normal", &ContactReport::normal)
      .def_readonly("penetration", &ContactReport::penetration)
      .def_readonly("normal_force", &ContactReport::normal_force)
      .def_readonly("tangential_force", &ContactReport::tangential_force)
      .def_readonly("force", &ContactReport::force)
      .def_readonly("sliding_velocity", &ContactReport::sliding_velocity);

  m.def("fingertip_cylinder_geometry", &fingertip_cylinder_geometry, py::arg("o9"), py::arg("x9"), py::arg("c_m"),
        py::arg("rotation"), py::arg("radius"), py::arg("half_length"), py::arg("fingertip_radius"),
        "Fingertip sphere against the cylinder (eqs 11-16).");
  m.def(
      "cylinder_floor_geometry",
      [](const Vector3& c_m, const Matrix3& rotation, double radius, double half_length, double floor_z, int rim_points) {
        std::vector<Eigen::Vector2d> directions;
        for (int k = 0; k < rim_points; ++k) {
          const double angle = 2.0 * M_PI * k / rim_points;
          directions.emplace_back(std::cos(angle), std::sin(angle));
        }
        return cylinder_floor_geometry(c_m, rotation, radius, half_length, floor_z, directions);
      },
      py::arg("c_m"), py::arg("rotation"), py::arg("radius"), py::arg("half_length"), py::arg("floor_z"),
      py::arg("rim_points"), "The object's rims against the floor, each sampled at rim_points points.");
  m.def("sphere_floor_geometry", &sphere_floor_geometry, py::arg("centre"), py::arg("radius"), py::arg("floor_z"),
        "A fingertip sphere against the floor.");
  m.def("friction_coefficient", &friction_coefficient, py::arg("sliding_speed"), py::arg("parameters"), "eq 19");
  m.def("normal_force", &normal_force, py::arg("distance"), py::arg("normal_velocity"), py::arg("parameters"),
        "eq 18");
  m.def("lugre_friction", &lugre_friction, py::arg("bristle"), py::arg("tangential_velocity"), py::arg("normal"),
        py::arg("normal_force"), py::arg("parameters"), "LuGre friction, eq 20 in steady sliding.");
  m.def("integrator_order", [](const std::string& scheme) { return butcher_tableau(scheme).order; },
        py::arg("scheme"));

  py::class_<Evaluation>(m, "Evaluation")
      .def_readonly("acceleration", &Evaluation::acceleration)
      .def_readonly("object_acceleration", &Evaluation::object_acceleration)
      .def_readonly("contacts", &Evaluation::contacts)
      .def_readonly("fingertip_wrenches", &Evaluation::fingertip_wrenches);

  py::class_<Multibody>(m, "Multibody")
      .def(py::init<const ModelParameters&>(), py::arg("parameters"))
      .def_property_readonly("nq", &Multibody::nq)
      .def_property_readonly("nv", &Multibody::nv)
      .def_property_readonly("num_actuated", &Multibody::num_actuated)
      .def_property_readonly("num_thrusters", &Multibody::num_thrusters)
      .def("frame_names", &Multibody::frame_names)
      .def("set_state", &Multibody::set_state, py::arg("q"), py::arg("v"), py::arg("object_q"), py::arg("object_v"))
      .def("q", &Multibody::q)
      .def("v", &Multibody::v)
      .def("object_q", &Multibody::object_q)
      .def("object_v", &Multibody::object_v)
      .def("bristles", &Multibody::bristles)
      .def("set_bristles", &Multibody::set_bristles)
      .def_property("time", &Multibody::time, &Multibody::set_time)
      .def("set_commands", &Multibody::set_commands, py::arg("thrust"), py::arg("effort"))
      .def("set_actuator_state", &Multibody::set_actuator_state, py::arg("thrust"), py::arg("effort"))
      .def("applied_thrust", &Multibody::applied_thrust)
      .def("applied_effort", &Multibody::applied_effort)
      .def("propeller_matrix", &Multibody::propeller_matrix)
      .def("step", &Multibody::step, py::arg("steps"), py::call_guard<py::gil_scoped_release>())
      .def("state_derivative", &Multibody::state_derivative)
      .def("acceleration", &Multibody::acceleration)
      .def("object_acceleration", &Multibody::object_acceleration)
      .def("mass_matrix", &Multibody::mass_matrix)
      .def("contacts", &Multibody::contacts)
      .def("evaluation", &Multibody::evaluation)
      .def("fingertip_wrenches", &Multibody::fingertip_wrenches)
      .def("frame_placement", &Multibody::frame_placement, py::arg("frame"))
      .def("frame_placements", &Multibody::frame_placements, py::arg("frames"))
      .def("frame_velocity", &Multibody::frame_velocity, py::arg("frame"))
      .def("kinetic_energy", &Multibody::kinetic_energy);
}
