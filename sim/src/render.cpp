#include "vamm/sim/render.hpp"

// OSMesa renders into client memory on the CPU, so the same code runs with or without a GPU.
#include <GL/osmesa.h>

#include <algorithm>
#include <cstring>
#include <string>
#include <utility>

namespace vamm::sim {

namespace {

// Enough for the WMM, the door, obstacles and the decorations MuJoCo adds (sites, lights).
constexpr int kMaxGeoms = 2000;

}  // namespace

struct Renderer::Context {
  const mjModel* model = nullptr;
  mjData* data = nullptr;
  OSMesaContext osmesa = nullptr;
  // OSMesa needs a colour buffer to be made current; MuJoCo then draws into its own offscreen
  // framebuffer object, so this buffer is never read.
  std::vector<unsigned char> window;
  int width = 0;
  int height = 0;
  mjvScene scene;
  mjrContext render;
  mjvOption option;
  bool scene_made = false;
  bool render_made = false;
  bool dirty = true;

  ~Context() {
    // The GL objects belong to this context: free them with it current (nothing to report on failure).
    if (osmesa != nullptr) OSMesaMakeCurrent(osmesa, window.data(), GL_UNSIGNED_BYTE, width, height);
    if (render_made) mjr_freeContext(&render);
    if (scene_made) mjv_freeScene(&scene);
    if (osmesa != nullptr) OSMesaDestroyContext(osmesa);
    if (data != nullptr) mj_deleteData(data);
  }

  void make_current() {
    if (!OSMesaMakeCurrent(osmesa, window.data(), GL_UNSIGNED_BYTE, width, height))
      throw SimulationError("render: OSMesaMakeCurrent failed");
  }

  // Body, geom, site, camera and light poses of the state: all a scene needs, no dynamics.
  void update_kinematics() {
    if (!dirty) return;
    mj_kinematics(model, data);
    mj_camlight(model, data);
    dirty = false;
  }
};

Renderer::Renderer(const mjModel* model, int width, int height) : context_(std::make_unique<Context>()) {
  if (model == nullptr) throw SimulationError("render: no model");
  Context& c = *context_;
  c.model = model;
  const int max_width = model->vis.global.offwidth;
  const int max_height = model->vis.global.offheight;
  c.width = width == 0 ? max_width : width;
  c.height = height == 0 ? max_height : height;
  if (c.width < 1 || c.width > max_width || c.height < 1 || c.height > max_height)
    throw SimulationError("render: size " + std::to_string(c.width) + "x" + std::to_string(c.height) +
                          " outside the model's offscreen buffer 1.." + std::to_string(max_width) + " x 1.." +
                          std::to_string(max_height) + " (<visual><global offwidth offheight>)");
  c.data = mj_makeData(model);
  if (c.data == nullptr) throw SimulationError("render: cannot allocate mjData");

  // RGBA, 24-bit depth, 8-bit stencil, no accumulation buffer (REFERENCE: MuJoCo 2.2.2 offscreen).
  c.osmesa = OSMesaCreateContextExt(OSMESA_RGBA, 24, 8, 0, nullptr);
  if (c.osmesa == nullptr) throw SimulationError("render: OSMesaCreateContextExt failed");
  c.window.assign(static_cast<std::size_t>(c.width) * static_cast<std::size_t>(c.height) * 4, 0);
  c.make_current();

  mjv_defaultOption(&c.option);
  mjv_defaultScene(&c.scene);
  mjv_makeScene(model, &c.scene, kMaxGeoms);
  c.scene_made = true;
  mjr_defaultContext(&c.render);
  mjr_makeContext(model, &c.render, mjFONTSCALE_100);
  c.render_made = true;
  mjr_setBuffer(mjFB_OFFSCREEN, &c.render);
  if (c.render.currentBuffer != mjFB_OFFSCREEN)
    throw SimulationError("render: the GL context has no offscreen framebuffer");
}

Renderer::~Renderer() = default;
Renderer::Renderer(Renderer&&) noexcept = default;
Renderer& Renderer::operator=(Renderer&&) noexcept = default;

int Renderer::width() const noexcept { return context_->width; }
int Renderer::height() const noexcept { return context_->height; }
const mjData* Renderer::data() const noexcept { return context_->data; }

void Renderer::set_state(const mjData* data) {
  Context& c = *context_;
  if (data == nullptr) throw SimulationError("render: no data");
  const mjModel* m = c.model;
  std::copy_n(data->qpos, m->nq, c.data->qpos);
  std::copy_n(data->mocap_pos, 3 * m->nmocap, c.data->mocap_pos);
  std::copy_n(data->mocap_quat, 4 * m->nmocap, c.data->mocap_quat);
  c.dirty = true;
}

void Renderer::set_state(const Physics& physics) {
  const mjModel* m = context_->model;
  const mjModel* other = physics.model();
  if (other->nq != m->nq || other->nmocap != m->nmocap)
    throw SimulationError("render: the state of '" + physics.source() + "' (nq " + std::to_string(other->nq) +
                          ") is not of the renderer's model (nq " + std::to_string(m->nq) + ")");
  set_state(physics.data());
}

void Renderer::set_joint(const std::string& name, double value) {
  Context& c = *context_;
  const int joint = mj_name2id(c.model, mjOBJ_JOINT, name.c_str());
  if (joint < 0) throw SimulationError("render: the model has no joint '" + name + "'");
  const int type = c.model->jnt_type[joint];
  if (type != mjJNT_HINGE && type != mjJNT_SLIDE)
    throw SimulationError("render: joint '" + name + "' is not a hinge or slide joint");
  c.data->qpos[c.model->jnt_qposadr[joint]] = value;
  c.dirty = true;
}

void Renderer::reset() {
  mj_resetData(context_->model, context_->data);
  context_->dirty = true;
}

Frame Renderer::render(const Camera& camera) {
  Context& c = *context_;
  mjvCamera view;
  mjv_defaultCamera(&view);
  if (camera.name.empty()) {
    view.type = mjCAMERA_FREE;
    std::copy(camera.lookat.begin(), camera.lookat.end(), view.lookat);
    view.distance = camera.distance;
    view.azimuth = camera.azimuth;
    view.elevation = camera.elevation;
  } else {
    const int id = mj_name2id(c.model, mjOBJ_CAMERA, camera.name.c_str());
    if (id < 0) throw SimulationError("render: the model has no camera '" + camera.name + "'");
    view.type = mjCAMERA_FIXED;
    view.fixedcamid = id;
  }
  c.update_kinematics();
  c.make_current();
  mjv_updateScene(c.model, c.data, &c.option, nullptr, &view, mjCAT_ALL, &c.scene);
  const mjrRect viewport = {0, 0, c.width, c.height};
  mjr_setBuffer(mjFB_OFFSCREEN, &c.render);
  mjr_render(viewport, &c.scene, &c.render);

  Frame frame;
  frame.width = c.width;
  frame.height = c.height;
  const std::size_t row = static_cast<std::size_t>(c.width) * 3;
  std::vector<std::uint8_t> bottom_up(row * static_cast<std::size_t>(c.height));
  mjr_readPixels(bottom_up.data(), nullptr, viewport, &c.render);
  // OpenGL's rows start at the bottom of the image.
  frame.rgb.resize(bottom_up.size());
  for (int r = 0; r < c.height; ++r)
    std::memcpy(frame.rgb.data() + row * static_cast<std::size_t>(r),
                bottom_up.data() + row * static_cast<std::size_t>(c.height - 1 - r), row);
  return frame;
}

}  // namespace vamm::sim
