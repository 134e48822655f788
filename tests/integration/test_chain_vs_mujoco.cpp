// The chain and the mobile manipulator against MuJoCo 2.2.2's own kinematics of the same URDF.
#include <mujoco/mujoco.h>

#include <catch2/catch.hpp>

#include <Eigen/Dense>
#include <cstdio>
#include <fstream>
#include <memory>
#include <random>
#include <sstream>
#include <string>

#include "vamm/base.hpp"
#include "vamm/mobile_manipulator.hpp"
#include "vamm/urdf.hpp"

namespace {

const std::string kGen3 = std::string(VAMM_SOURCE_DIR) + "/sim/models/gen3/gen3.urdf";

struct ModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
struct DataDeleter {
  void operator()(mjData* d) const { mj_deleteData(d); }
};
using ModelPtr = std::unique_ptr<mjModel, ModelDeleter>;
using DataPtr = std::unique_ptr<mjData, DataDeleter>;

ModelPtr load(const std::string& path) {
  char error[1000] = "";
  ModelPtr model(mj_loadXML(path.c_str(), nullptr, error, sizeof error));
  INFO(error);
  REQUIRE(model);
  return model;
}

using RowJacobian = Eigen::Matrix<double, 3, Eigen::Dynamic, Eigen::RowMajor>;

Eigen::Isometry3d body_pose(const mjData* d, int body) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(d->xmat + 9 * body);
  pose.translation() = Eigen::Map<const Eigen::Vector3d>(d->xpos + 3 * body);
  return pose;
}

// MJCF of the arm as MuJoCo itself compiled it from the URDF (full precision), mounted on a planar
// base: slide x, slide y, hinge yaw, as q_b = [x, y, theta], and a site at the tool frame.
std::string wmm_mjcf(const mjModel* arm, const Eigen::Vector3d& mount_position, double mount_yaw) {
  std::ostringstream xml;
  xml.precision(17);
  xml << "<mujoco><compiler angle='radian' autolimits='true'/><worldbody>"
      << "<body name='mobile_base'><inertial pos='0 0 0' mass='40' diaginertia='2 2 3'/>"
      << "<joint name='base_x' type='slide' axis='1 0 0'/><joint name='base_y' type='slide' axis='0 1 0'/>"
      << "<joint name='base_yaw' type='hinge' axis='0 0 1'/>"
      << "<body name='mount' pos='" << mount_position.transpose() << "' euler='0 0 " << mount_yaw << "'>";
  int depth = 0;
  for (int b = 1; b < arm->nbody; ++b) {
    // Bodies come depth-first; close the ones that are not ancestors of b.
    int parent_depth = 0;
    for (int p = arm->body_parentid[b]; p != 0; p = arm->body_parentid[p]) ++parent_depth;
    for (; depth > parent_depth; --depth) xml << "</body>";
    const double* pos = arm->body_pos + 3 * b;
    const double* quat = arm->body_quat + 4 * b;
    xml << "<body name='" << mj_id2name(arm, mjOBJ_BODY, b) << "' pos='" << pos[0] << ' ' << pos[1] << ' '
        << pos[2] << "' quat='" << quat[0] << ' ' << quat[1] << ' ' << quat[2] << ' ' << quat[3] << "'>";
    if (arm->body_mass[b] > 0) {
      const double* inertia = arm->body_inertia + 3 * b;
      xml << "<inertial pos='0 0 0' mass='" << arm->body_mass[b] << "' diaginertia='" << inertia[0] << ' '
          << inertia[1] << ' ' << inertia[2] << "'/>";
    }
    for (int j = 0; j < arm->njnt; ++j) {
      if (arm->jnt_bodyid[j] != b) continue;
      const double* axis = arm->jnt_axis + 3 * j;
      xml << "<joint name='" << mj_id2name(arm, mjOBJ_JOINT, j) << "' type='hinge' axis='" << axis[0] << ' '
          << axis[1] << ' ' << axis[2] << "'/>";
    }
    if (std::string(mj_id2name(arm, mjOBJ_BODY, b)) == "tool_frame") xml << "<site name='tool' size='0.01'/>";
    depth = parent_depth + 1;
  }
  for (; depth > 0; --depth) xml << "</body>";
  xml << "</body></body></worldbody></mujoco>";
  return xml.str();
}

}  // namespace

TEST_CASE("every frame, the tool pose and the tool Jacobian equal MuJoCo's for the Gen3 URDF") {
  ModelPtr model = load(kGen3);
  DataPtr data(mj_makeData(model.get()));
  const auto loaded = vamm::urdf::load_chain_from_file<double, 7>(kGen3, "base_link", "tool_frame");
  auto chain = loaded.chain;
  REQUIRE(model->nv == 7);
  for (int i = 0; i < 7; ++i) {
    const int joint = mj_name2id(model.get(), mjOBJ_JOINT, loaded.joint_names[std::size_t(i)].c_str());
    REQUIRE(model->jnt_qposadr[joint] == i);
    if (model->jnt_limited[joint]) {
      CHECK(model->jnt_range[2 * joint] == chain.lower_limits()(i));
      CHECK(model->jnt_range[2 * joint + 1] == chain.upper_limits()(i));
    } else {
      CHECK(std::isinf(chain.upper_limits()(i)));
    }
  }
  const int tool = mj_name2id(model.get(), mjOBJ_BODY, "tool_frame");
  const int bracelet = mj_name2id(model.get(), mjOBJ_BODY, "bracelet_link");
  REQUIRE(tool > 0);

  std::mt19937 rng(17);
  std::uniform_real_distribution<double> angle(-2.2, 2.2);
  RowJacobian jacp(3, 7), jacr(3, 7), point_jacp(3, 7), point_jacr(3, 7);
  for (int trial = 0; trial < 25; ++trial) {
    Eigen::Matrix<double, 7, 1> q;
    for (int i = 0; i < 7; ++i) q(i) = angle(rng);
    Eigen::Map<Eigen::Matrix<double, 7, 1>>(data->qpos) = q;
    mj_kinematics(model.get(), data.get());
    mj_comPos(model.get(), data.get());
    REQUIRE(chain.update(q) == vamm::Status::Ok);

    for (int i = 0; i < 7; ++i) {
      const int body = mj_name2id(model.get(), mjOBJ_BODY, loaded.link_names[std::size_t(i)].c_str());
      CHECK((chain.frame(i).matrix() - body_pose(data.get(), body).matrix()).cwiseAbs().maxCoeff() < 1e-12);
    }
    CHECK((chain.tool_pose().matrix() - body_pose(data.get(), tool).matrix()).cwiseAbs().maxCoeff() < 1e-12);

    mj_jacBody(model.get(), data.get(), jacp.data(), jacr.data(), tool);
    CHECK((chain.jacobian().topRows<3>() - jacp).cwiseAbs().maxCoeff() < 1e-12);
    CHECK((chain.jacobian().bottomRows<3>() - jacr).cwiseAbs().maxCoeff() < 1e-12);
    // The same point taken as a point on the last moving link.
    const Eigen::Vector3d point = chain.tool_pose().translation();
    mj_jac(model.get(), data.get(), point_jacp.data(), point_jacr.data(), point.data(), bracelet);
    CHECK((chain.jacobian().topRows<3>() - point_jacp).cwiseAbs().maxCoeff() < 1e-12);
  }
}

TEST_CASE("the mobile manipulator's EE pose and J_q equal mj_jacSite of the arm on a planar base") {
  ModelPtr arm = load(kGen3);
  const Eigen::Vector3d mount_position(0.2, -0.03, 0.3);
  const double mount_yaw = 0.4;
  const std::string path = "vamm_test_wmm_from_urdf.xml";
  std::ofstream(path) << wmm_mjcf(arm.get(), mount_position, mount_yaw);
  ModelPtr model = load(path);
  std::remove(path.c_str());
  DataPtr data(mj_makeData(model.get()));
  REQUIRE(model->nv == 10);
  const int site = mj_name2id(model.get(), mjOBJ_SITE, "tool");
  REQUIRE(site >= 0);

  const vamm::MecanumBased base(0.0762, 0.25, 0.24);
  vamm::MobileManipulator<vamm::MecanumBased, vamm::ChainXd> wmm(
      base, vamm::urdf::chain_from_file(kGen3, "base_link", "tool_frame"),
      vamm::mount_from_xyz_yaw(mount_position.x(), mount_position.y(), mount_position.z(), mount_yaw));

  std::mt19937 rng(23);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  RowJacobian jacp(3, 10), jacr(3, 10);
  for (int trial = 0; trial < 25; ++trial) {
    Eigen::Matrix<double, 10, 1> q;
    for (int i = 0; i < 10; ++i) q(i) = u(rng);
    Eigen::Map<Eigen::Matrix<double, 10, 1>>(data->qpos) = q;
    mj_kinematics(model.get(), data.get());
    mj_comPos(model.get(), data.get());
    REQUIRE(wmm.update(q) == vamm::Status::Ok);

    const Eigen::Vector3d site_position = Eigen::Map<const Eigen::Vector3d>(data->site_xpos + 3 * site);
    const Eigen::Matrix3d site_rotation =
        Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(data->site_xmat + 9 * site);
    CHECK((wmm.ee_pose().translation() - site_position).cwiseAbs().maxCoeff() < 1e-12);
    CHECK((wmm.ee_pose().linear() - site_rotation).cwiseAbs().maxCoeff() < 1e-12);

    mj_jacSite(model.get(), data.get(), jacp.data(), jacr.data(), site);
    CHECK((wmm.generalized_jacobian().topRows<3>() - jacp).cwiseAbs().maxCoeff() < 1e-12);
    CHECK((wmm.generalized_jacobian().bottomRows<3>() - jacr).cwiseAbs().maxCoeff() < 1e-12);
    // Eq. 1: J = [J_qb G, J_m] from MuJoCo's J_q and the base model's G.
    Eigen::Matrix<double, 6, 10> mujoco_jq;
    mujoco_jq << jacp, jacr;
    Eigen::Matrix<double, 6, 11> expected;
    expected << mujoco_jq.leftCols<3>() * base.G(q.head<3>()), mujoco_jq.rightCols<7>();
    CHECK((wmm.ee_jacobian() - expected).cwiseAbs().maxCoeff() < 1e-12);
  }
}
