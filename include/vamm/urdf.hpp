#pragma once
// Building a Chain from a URDF description between a root and a tip link (urdfdom; target vamm::urdf).
// Not part of the firmware-safe umbrella: urdfdom needs exceptions and the heap. Revolute, continuous,
// prismatic and fixed joints are supported; fixed joints fold into the next joint's origin or, after
// the last moving joint, into the chain's tool offset. Every failure throws vamm::Error naming the
// source (file path or "<string>") and the reason.
#include <urdf_parser/urdf_parser.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cstddef>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "vamm/chain.hpp"
#include "vamm/error.hpp"

namespace vamm::urdf {

// The chain and the URDF names that go with it: joint_names[i] is the i-th moving joint and
// link_names[i] the child link whose pose Chain::frame(i) is.
template <typename Scalar_, int Joints_>
struct LoadedChain {
  Chain<Scalar_, Joints_> chain;
  std::vector<std::string> joint_names;
  std::vector<std::string> link_names;
};

namespace detail {

[[noreturn]] inline void fail(const std::string& source, const std::string& reason) {
  throw Error("urdf " + source + ": " + reason);
}

template <typename Scalar_>
Eigen::Transform<Scalar_, 3, Eigen::Isometry> to_transform(const ::urdf::Pose& pose) {
  const Eigen::Quaternion<double> rotation(pose.rotation.w, pose.rotation.x, pose.rotation.y,
                                           pose.rotation.z);
  Eigen::Isometry3d transform = Eigen::Isometry3d::Identity();
  transform.linear() = rotation.normalized().toRotationMatrix();
  transform.translation() << pose.position.x, pose.position.y, pose.position.z;
  return transform.cast<Scalar_>();
}

// URDF leaves velocity and effort limits of a continuous joint optional (read as 0): no limit.
template <typename Scalar_>
Scalar_ limit_or_infinite(double value) {
  return value > 0.0 ? Scalar_(value) : std::numeric_limits<Scalar_>::infinity();
}

template <typename Scalar_>
ChainJoint<Scalar_> to_chain_joint(const ::urdf::Joint& joint, const std::string& source) {
  ChainJoint<Scalar_> result;
  result.axis = Eigen::Vector3d(joint.axis.x, joint.axis.y, joint.axis.z).cast<Scalar_>();
  result.type = joint.type == ::urdf::Joint::PRISMATIC ? JointType::Prismatic : JointType::Revolute;
  if (!(result.axis.norm() > Scalar_(1e-9))) fail(source, "joint '" + joint.name + "' has a zero axis");
  if (joint.limits) {
    if (joint.type != ::urdf::Joint::CONTINUOUS) {
      result.lower = Scalar_(joint.limits->lower);
      result.upper = Scalar_(joint.limits->upper);
      if (!(result.lower <= result.upper))
        fail(source, "joint '" + joint.name + "' has lower limit above upper limit");
    }
    result.velocity_limit = limit_or_infinite<Scalar_>(joint.limits->velocity);
    result.effort_limit = limit_or_infinite<Scalar_>(joint.limits->effort);
  }
  return result;
}

inline const char* joint_type_name(int type) {
  switch (type) {
    case ::urdf::Joint::FLOATING:
      return "floating";
    case ::urdf::Joint::PLANAR:
      return "planar";
    default:
      return "unknown";
  }
}

// The joints from root down to tip, in chain order; throws when tip does not descend from root.
inline std::vector<::urdf::JointConstSharedPtr> joints_between(const ::urdf::ModelInterface& model,
                                                               const std::string& root,
                                                               const std::string& tip,
                                                               const std::string& source) {
  if (!model.getLink(root)) fail(source, "unknown link '" + root + "'");
  ::urdf::LinkConstSharedPtr link = model.getLink(tip);
  if (!link) fail(source, "unknown link '" + tip + "'");
  std::vector<::urdf::JointConstSharedPtr> path;
  while (link->name != root) {
    if (!link->parent_joint)
      fail(source, "no path from link '" + root + "' down to link '" + tip + "' ('" + tip +
                       "' does not descend from '" + root + "')");
    // urdfdom accepts a joint whose parent is its own child (or a longer cycle): a walk up the tree
    // longer than the number of links has gone round one, and would otherwise never end.
    if (path.size() >= model.links_.size())
      fail(source, "the parent joints above link '" + tip + "' form a cycle (joint '" +
                       link->parent_joint->name + "')");
    path.push_back(link->parent_joint);
    link = model.getLink(link->parent_joint->parent_link_name);
    if (!link) fail(source, "joint '" + path.back()->name + "' has an unknown parent link");
  }
  std::reverse(path.begin(), path.end());
  return path;
}

// The offset of the first byte that does not belong to a well-formed UTF-8 sequence (RFC 3629: no
// overlong forms, no surrogates, nothing above U+10FFFF), or npos for valid UTF-8. urdfdom parses with
// TinyXML 2.6, which steps over a multi-byte character by the length its lead byte announces without
// looking for the end of the text: a lead byte near the end makes it read past the buffer (found by
// fuzzing). Valid UTF-8 keeps every such step inside the text, since no continuation byte is 0.
inline std::size_t invalid_utf8_offset(const std::string& text) {
  const auto byte = [&text](std::size_t i) { return static_cast<unsigned char>(text[i]); };
  const auto continuation = [&](std::size_t i, unsigned char low = 0x80, unsigned char high = 0xBF) {
    return i < text.size() && byte(i) >= low && byte(i) <= high;
  };
  std::size_t i = 0;
  while (i < text.size()) {
    const unsigned char lead = byte(i);
    std::size_t length = 0;
    if (lead < 0x80) {
      length = 1;
    } else if (lead >= 0xC2 && lead <= 0xDF) {
      length = continuation(i + 1) ? 2 : 0;
    } else if (lead >= 0xE0 && lead <= 0xEF) {
      const unsigned char low = lead == 0xE0 ? 0xA0 : 0x80, high = lead == 0xED ? 0x9F : 0xBF;
      length = continuation(i + 1, low, high) && continuation(i + 2) ? 3 : 0;
    } else if (lead >= 0xF0 && lead <= 0xF4) {
      const unsigned char low = lead == 0xF0 ? 0x90 : 0x80, high = lead == 0xF4 ? 0x8F : 0xBF;
      length = continuation(i + 1, low, high) && continuation(i + 2) && continuation(i + 3) ? 4 : 0;
    }
    if (length == 0) return i;
    i += length;
  }
  return std::string::npos;
}

}  // namespace detail

// From URDF text; `source` names it in error messages.
template <typename Scalar_ = double, int Joints_ = Eigen::Dynamic>
LoadedChain<Scalar_, Joints_> load_chain_from_string(const std::string& xml, const std::string& root,
                                                     const std::string& tip,
                                                     const std::string& source = "<string>") {
  const std::size_t malformed = detail::invalid_utf8_offset(xml);
  if (malformed != std::string::npos)
    detail::fail(source, "not UTF-8 text: byte " + std::to_string(malformed) +
                             " does not begin a well-formed UTF-8 character (XML's default encoding)");
  const ::urdf::ModelInterfaceSharedPtr model = ::urdf::parseURDF(xml);
  if (!model) detail::fail(source, "parse failure (not a valid URDF robot description)");
  using Transform = Eigen::Transform<Scalar_, 3, Eigen::Isometry>;
  std::vector<ChainJoint<Scalar_>> joints;
  std::vector<std::string> joint_names, link_names;
  Transform pending = Transform::Identity();  // fixed joints not yet folded into a moving one
  for (const auto& joint : detail::joints_between(*model, root, tip, source)) {
    const Transform origin = detail::to_transform<Scalar_>(joint->parent_to_joint_origin_transform);
    switch (joint->type) {
      case ::urdf::Joint::FIXED:
        pending = pending * origin;
        break;
      case ::urdf::Joint::REVOLUTE:
      case ::urdf::Joint::CONTINUOUS:
      case ::urdf::Joint::PRISMATIC: {
        ChainJoint<Scalar_> converted = detail::to_chain_joint<Scalar_>(*joint, source);
        converted.origin = pending * origin;
        pending = Transform::Identity();
        joints.push_back(converted);
        joint_names.push_back(joint->name);
        link_names.push_back(joint->child_link_name);
        break;
      }
      default:
        detail::fail(source, "joint '" + joint->name + "' has unsupported type " +
                                 detail::joint_type_name(joint->type) +
                                 " (supported: revolute, continuous, prismatic, fixed)");
    }
  }
  if (joints.empty()) detail::fail(source, "no moving joint between '" + root + "' and '" + tip + "'");
  if (Joints_ != Eigen::Dynamic && static_cast<int>(joints.size()) != Joints_)
    detail::fail(source, "chain '" + root + "' -> '" + tip + "' has " + std::to_string(joints.size()) +
                             " moving joints, expected " + std::to_string(Joints_));
  try {
    Chain<Scalar_, Joints_> chain(joints.data(), static_cast<int>(joints.size()), pending);
    return {std::move(chain), std::move(joint_names), std::move(link_names)};
  } catch (const Error& error) {
    detail::fail(source, std::string("chain '") + root + "' -> '" + tip + "': " + error.what());
  }
}

template <typename Scalar_ = double, int Joints_ = Eigen::Dynamic>
LoadedChain<Scalar_, Joints_> load_chain_from_file(const std::string& path, const std::string& root,
                                                   const std::string& tip) {
  std::ifstream file(path);
  if (!file) detail::fail("'" + path + "'", "missing file (cannot open it for reading)");
  std::ostringstream text;
  text << file.rdbuf();
  return load_chain_from_string<Scalar_, Joints_>(text.str(), root, tip, "'" + path + "'");
}

template <typename Scalar_ = double, int Joints_ = Eigen::Dynamic>
Chain<Scalar_, Joints_> chain_from_string(const std::string& xml, const std::string& root,
                                          const std::string& tip) {
  return load_chain_from_string<Scalar_, Joints_>(xml, root, tip).chain;
}

template <typename Scalar_ = double, int Joints_ = Eigen::Dynamic>
Chain<Scalar_, Joints_> chain_from_file(const std::string& path, const std::string& root,
                                        const std::string& tip) {
  return load_chain_from_file<Scalar_, Joints_>(path, root, tip).chain;
}

}  // namespace vamm::urdf
