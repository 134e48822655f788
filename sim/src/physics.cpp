#include "vamm/sim/physics.hpp"

#include <cstring>
#include <utility>

namespace vamm::sim {

namespace {

// MuJoCo's default warning handler prints and appends to MUJOCO_LOG.TXT in the working directory. The
// harness reads the warning counters instead and reports through exceptions, so it silences the
// handler unless the application installed its own.
void ignore_warning(const char*) {}

void install_warning_handler() {
  if (mju_user_warning == nullptr) mju_user_warning = ignore_warning;
}

std::string trimmed(const char* text) {
  std::string message(text);
  while (!message.empty() && (message.back() == '\n' || message.back() == ' ')) message.pop_back();
  return message;
}

const char* warning_name(int warning) {
  switch (warning) {
    case mjWARN_BADQPOS:
      return "qpos";
    case mjWARN_BADQVEL:
      return "qvel";
    default:
      return "qacc";
  }
}

}  // namespace

Physics::Physics(mjModel* model, std::string source) : model_(model), source_(std::move(source)) {
  data_ = mj_makeData(model_);
  if (data_ == nullptr) {
    mj_deleteModel(model_);
    throw SimulationError("cannot allocate mjData for '" + source_ + "'");
  }
  reset();
}

Physics Physics::from_file(const std::string& path) {
  install_warning_handler();
  char error[1024] = "";
  mjModel* model = mj_loadXML(path.c_str(), nullptr, error, sizeof(error));
  if (model == nullptr) throw SimulationError("cannot load MJCF '" + path + "': " + trimmed(error));
  return Physics(model, path);
}

Physics Physics::from_xml(const std::string& xml, const std::string& path) {
  install_warning_handler();
  // The text goes into a virtual file system under the full path: MuJoCo then resolves <include>
  // relative to that path's directory.
  mjVFS vfs;
  mj_defaultVFS(&vfs);
  if (mj_makeEmptyFileVFS(&vfs, path.c_str(), static_cast<int>(xml.size())) != 0)
    throw SimulationError("cannot stage MJCF text as '" + path + "'");
  const int file = mj_findFileVFS(&vfs, path.c_str());
  std::memcpy(vfs.filedata[file], xml.data(), xml.size());
  char error[1024] = "";
  mjModel* model = mj_loadXML(path.c_str(), &vfs, error, sizeof(error));
  mj_deleteVFS(&vfs);
  if (model == nullptr) throw SimulationError("cannot load MJCF '" + path + "': " + trimmed(error));
  return Physics(model, path);
}

Physics::Physics(Physics&& other) noexcept
    : model_(std::exchange(other.model_, nullptr)),
      data_(std::exchange(other.data_, nullptr)),
      source_(std::move(other.source_)),
      diverged_(other.diverged_) {
  std::memcpy(warnings_seen_, other.warnings_seen_, sizeof(warnings_seen_));
}

Physics& Physics::operator=(Physics&& other) noexcept {
  if (this != &other) {
    if (data_ != nullptr) mj_deleteData(data_);
    if (model_ != nullptr) mj_deleteModel(model_);
    model_ = std::exchange(other.model_, nullptr);
    data_ = std::exchange(other.data_, nullptr);
    source_ = std::move(other.source_);
    diverged_ = other.diverged_;
    std::memcpy(warnings_seen_, other.warnings_seen_, sizeof(warnings_seen_));
  }
  return *this;
}

Physics::~Physics() {
  if (data_ != nullptr) mj_deleteData(data_);
  if (model_ != nullptr) mj_deleteModel(model_);
}

void Physics::reset() {
  mj_resetData(model_, data_);
  std::memset(warnings_seen_, 0, sizeof(warnings_seen_));
  diverged_ = false;
  synchronize();
}

void Physics::reset_keyframe(const std::string& name) {
  const int key = id(mjOBJ_KEY, name);
  if (key < 0) throw SimulationError("'" + source_ + "' has no keyframe '" + name + "'");
  mj_resetDataKeyframe(model_, data_, key);
  std::memset(warnings_seen_, 0, sizeof(warnings_seen_));
  diverged_ = false;
  synchronize();
}

void Physics::synchronize() { step_kinematics(); }

void Physics::step_dynamics() {
  if (diverged_) throw DivergenceError("'" + source_ + "' diverged earlier; reset() before stepping again");
  const double time = data_->time;
  mj_step2(model_, data_);
  check("dynamics", time);
}

void Physics::step_kinematics() {
  const double time = data_->time;
  mj_step1(model_, data_);
  check("kinematics", time);
}

void Physics::step() {
  step_dynamics();
  step_kinematics();
}

int Physics::id(mjtObj type, const std::string& name) const { return mj_name2id(model_, type, name.c_str()); }

int Physics::require_id(mjtObj type, const std::string& name) const {
  const int found = id(type, name);
  if (found < 0)
    throw SimulationError("'" + source_ + "' has no " + mju_type2Str(type) + " named '" + name + "'");
  return found;
}

// MuJoCo resets the data (time included) when it finds a bad value, so the time comes from before.
void Physics::check(const char* stage, double time) {
  for (int warning : {mjWARN_BADQPOS, mjWARN_BADQVEL, mjWARN_BADQACC}) {
    const int count = data_->warning[warning].number;
    if (count == warnings_seen_[warning]) continue;
    warnings_seen_[warning] = count;
    diverged_ = true;
    throw DivergenceError("'" + source_ + "' diverged in the " + stage +
                          " stage near t = " + std::to_string(time) + " s: bad " + warning_name(warning) +
                          " at dof " + std::to_string(data_->warning[warning].lastinfo) +
                          " (MuJoCo: " + trimmed(mju_warningText(warning, data_->warning[warning].lastinfo)) +
                          "); MuJoCo reset the state, the trial is void");
  }
}

}  // namespace vamm::sim
