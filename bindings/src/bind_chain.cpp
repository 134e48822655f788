#include <pybind11/eigen.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <string>
#include <vector>

#include "bindings.hpp"
#include "vamm/chain.hpp"
#include "vamm/gen3.hpp"
#if defined(VAMM_HAVE_URDF)
#include "vamm/urdf.hpp"
#endif

namespace py = pybind11;

namespace vamm::python {

namespace {

void update_or_throw(ChainXd& chain, const Eigen::VectorXd& q) {
  if (q.size() != chain.joints())
    throw Error("q has " + std::to_string(q.size()) + " entries, the chain has " +
                std::to_string(chain.joints()) + " joints");
  const Status status = chain.update(q);
  if (!ok(status)) throw Error(std::string("q: ") + to_string(status));
}

#if defined(VAMM_HAVE_URDF)
// The chain, with the URDF names of its moving joints and of the links whose poses frames() returns.
py::object to_python(const urdf::LoadedChain<double, Eigen::Dynamic>& loaded) {
  py::object chain = py::cast(loaded.chain);
  chain.attr("joint_names") = loaded.joint_names;
  chain.attr("link_names") = loaded.link_names;
  return chain;
}
#endif

}  // namespace

void bind_chain(py::module_& m) {
  py::enum_<JointType>(m, "JointType")
      .value("REVOLUTE", JointType::Revolute)
      .value("PRISMATIC", JointType::Prismatic);

  py::class_<ChainXd>(m, "Chain", py::dynamic_attr(),
                      "Serial chain: forward kinematics of every frame and the geometric Jacobian\n"
                      "(rows [v; w], root-frame axes) at the tool point.")
#if defined(VAMM_HAVE_URDF)
      .def_static(
          "from_urdf",
          [](const std::string& path, const std::string& root, const std::string& tip) {
            return to_python(urdf::load_chain_from_file<double>(path, root, tip));
          },
          py::arg("path"), py::arg("root"), py::arg("tip"),
          "Chain between links root and tip of a URDF file (ValueError naming file and reason).")
      .def_static(
          "from_urdf_string",
          [](const std::string& xml, const std::string& root, const std::string& tip) {
            return to_python(urdf::load_chain_from_string<double>(xml, root, tip));
          },
          py::arg("xml"), py::arg("root"), py::arg("tip"))
#endif
      .def_static(
          "gen3",
          [](double tool_length) {
            const auto fixed = gen3_chain<double>(tool_length);
            py::object chain = py::cast(ChainXd(&fixed.joint(0), fixed.joints(), fixed.tool_offset()));
            chain.attr("joint_names") = std::vector<std::string>{"joint_1", "joint_2", "joint_3", "joint_4",
                                                                 "joint_5", "joint_6", "joint_7"};
            chain.attr("link_names") = std::vector<std::string>{
                "shoulder_link",          "half_arm_1_link",        "half_arm_2_link", "forearm_link",
                "spherical_wrist_1_link", "spherical_wrist_2_link", "bracelet_link"};
            return chain;
          },
          py::arg("tool_length") = kGen3ToolLength<double>,
          "The Kinova Gen3 7-DoF, base_link to a tool point tool_length beyond the flange.")
      .def(
          "with_position_limits",
          [](py::object self, const Eigen::VectorXd& lower, const Eigen::VectorXd& upper) {
            py::object chain = py::cast(self.cast<const ChainXd&>().with_position_limits(lower, upper));
            for (const char* names : {"joint_names", "link_names"})
              if (py::hasattr(self, names)) chain.attr(names) = self.attr(names);
            return chain;
          },
          py::arg("lower"), py::arg("upper"),
          "The same chain with other position limits (rad or m; +-inf for none), e.g. soft stops inside\n"
          "the hardware's that vamm.JointPositionLimits then keeps. ValueError naming the joint whose\n"
          "lower limit is above its upper one.")
      .def_property_readonly("joints", &ChainXd::joints)
      .def_property_readonly("lower_limits",
                             [](const ChainXd& c) { return Eigen::VectorXd(c.lower_limits()); })
      .def_property_readonly("upper_limits",
                             [](const ChainXd& c) { return Eigen::VectorXd(c.upper_limits()); })
      .def_property_readonly("velocity_limits",
                             [](const ChainXd& c) { return Eigen::VectorXd(c.velocity_limits()); })
      .def_property_readonly("effort_limits",
                             [](const ChainXd& c) { return Eigen::VectorXd(c.effort_limits()); })
      .def_property_readonly("joint_types",
                             [](const ChainXd& c) {
                               std::vector<JointType> types;
                               for (int i = 0; i < c.joints(); ++i) types.push_back(c.joint(i).type);
                               return types;
                             })
      .def_property_readonly("tool_offset",
                             [](const ChainXd& c) { return Eigen::Matrix4d(c.tool_offset().matrix()); })
      .def(
          "forward",
          [](ChainXd& c, const Eigen::VectorXd& q) {
            update_or_throw(c, q);
            return Eigen::Matrix4d(c.tool_pose().matrix());
          },
          py::arg("q"), "Tool pose at q as a 4x4 homogeneous matrix.")
      .def(
          "frames",
          [](ChainXd& c, const Eigen::VectorXd& q) {
            update_or_throw(c, q);
            std::vector<Eigen::Matrix4d> frames;
            for (int i = 0; i < c.joints(); ++i) frames.emplace_back(c.frame(i).matrix());
            return frames;
          },
          py::arg("q"), "Pose of the child frame of every moving joint at q (list of 4x4).")
      .def(
          "jacobian",
          [](ChainXd& c, const Eigen::VectorXd& q) {
            update_or_throw(c, q);
            return Eigen::MatrixXd(c.jacobian());
          },
          py::arg("q"), "Geometric Jacobian at the tool point, shape (6, n), rows [v; w].")
      .def("__repr__", [](const ChainXd& c) { return "Chain(joints=" + std::to_string(c.joints()) + ")"; });

  m.def(
      "gen3_q0", [] { return Eigen::VectorXd(gen3_q0<double>()); },
      "Arm part of the paper's initial configuration: [0, 0, 0, 53, 0, 37, 0] deg in rad.");
}

}  // namespace vamm::python
