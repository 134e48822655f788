#include "kdl_peer.hpp"

#include <kdl/frames.hpp>
#include <kdl/segment.hpp>
#include <kdl/tree.hpp>
#include <kdl_parser/kdl_parser.hpp>
#include <map>
#include <stdexcept>

namespace vamm::bench {

namespace {

KDL::Segment tool_segment(double tool_length) {
  return KDL::Segment("tool", KDL::Joint("tool_fixed", KDL::Joint::None),
                      KDL::Frame(KDL::Vector(0.0, 0.0, tool_length)));
}

// Parsed once per path: kdl_parser logs a warning on every parse of a URDF whose root link has an
// inertia, and the cases would repeat it for every run.
const KDL::Chain& parsed_gen3_chain(const std::string& urdf_path) {
  static std::map<std::string, KDL::Chain> parsed;
  const auto found = parsed.find(urdf_path);
  if (found != parsed.end()) return found->second;
  KDL::Tree tree;
  if (!kdl_parser::treeFromFile(urdf_path, tree))
    throw std::runtime_error("kdl_parser cannot read " + urdf_path);
  KDL::Chain chain;
  if (!tree.getChain("base_link", "end_effector_link", chain))
    throw std::runtime_error("no chain base_link -> end_effector_link in " + urdf_path);
  if (chain.getNrOfJoints() != 7) throw std::runtime_error("the Gen3 chain should have 7 joints");
  return parsed.emplace(urdf_path, chain).first->second;
}

}  // namespace

KDL::Chain kdl_gen3_chain(const std::string& urdf_path, double tool_length) {
  KDL::Chain chain = parsed_gen3_chain(urdf_path);
  chain.addSegment(tool_segment(tool_length));
  return chain;
}

KDL::Chain kdl_wmm_chain(const std::string& urdf_path, const Eigen::Vector3d& mount_translation,
                         double mount_yaw, double tool_length) {
  KDL::Chain chain;
  chain.addSegment(KDL::Segment("base_x", KDL::Joint("base_x", KDL::Joint::TransX)));
  chain.addSegment(KDL::Segment("base_y", KDL::Joint("base_y", KDL::Joint::TransY)));
  const KDL::Frame mount(KDL::Rotation::RotZ(mount_yaw),
                         KDL::Vector(mount_translation.x(), mount_translation.y(), mount_translation.z()));
  chain.addSegment(KDL::Segment("base_yaw", KDL::Joint("base_yaw", KDL::Joint::RotZ), mount));
  chain.addChain(kdl_gen3_chain(urdf_path, tool_length));
  if (chain.getNrOfJoints() != 10)
    throw std::runtime_error("the mobile manipulator chain should have 10 joints");
  return chain;
}

}  // namespace vamm::bench
