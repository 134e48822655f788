// The URDF chain loader on arbitrary text: it returns a valid chain or throws vamm::Error, and never
// crashes, hangs or lets another exception escape (libFuzzer reports an escaped exception as a crash).
#include <console_bridge/console.h>

#include <string>

#include "fuzz_input.hpp"
#include "vamm/urdf.hpp"

namespace {

// urdfdom reports every parse error on the console; thousands of runs a second would drown the log.
const bool kQuiet = [] {
  console_bridge::setLogLevel(console_bridge::CONSOLE_BRIDGE_LOG_NONE);
  return true;
}();

void check_chain(vamm::ChainXd& chain) {
  using vamm::fuzz::expect;
  expect(chain.valid() && chain.joints() > 0, "a loaded chain must be valid");
  expect(vamm::ok(chain.update(Eigen::VectorXd::Zero(chain.joints()))), "q = 0 must be accepted");
  expect(chain.jacobian().allFinite() && chain.tool_pose().matrix().allFinite(), "finite kinematics");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const char* const kTips[] = {"tool_frame", "end_effector_link", "bracelet_link", "forearm_link",
                                      "base_link"};
  (void)kQuiet;
  vamm::fuzz::Input input(data, size);
  const char* tip = kTips[input.choice(5)];
  const std::string xml = input.rest();
  try {
    vamm::urdf::LoadedChain<double, Eigen::Dynamic> loaded =
        vamm::urdf::load_chain_from_string(xml, "base_link", tip);
    vamm::fuzz::expect(loaded.joint_names.size() == static_cast<std::size_t>(loaded.chain.joints()),
                       "one name per moving joint");
    check_chain(loaded.chain);
  } catch (const vamm::Error& error) {
    vamm::fuzz::expect(std::string(error.what()).find("<string>") != std::string::npos,
                       "the error must name its source");
  }
  return 0;
}
