#include <GL/osmesa.h>
#include <mujoco/mujoco.h>

#include <cmath>
#include <stdexcept>
#include <vector>

#include "server/sim/depth_renderer.h"

namespace gnbench {

struct OsmesaRenderer::Impl {
  OSMesaContext context = nullptr;
  std::vector<unsigned char> window;  // the context's own (unused) colour buffer
  mjModel* model = nullptr;
  mjData* data = nullptr;
  mjvScene scene;
  mjvCamera camera;
  mjvOption option;
  mjrContext render;
  std::vector<float> depth;
  double znear = 0, zfar = 0;
};

OsmesaRenderer::OsmesaRenderer(std::shared_ptr<const CompiledScene> scene, const CameraSpec& camera,
                               bool multisample)
    : DepthRenderer(std::move(scene), camera), impl_(std::make_unique<Impl>()) {
  Impl& p = *impl_;
  p.context = OSMesaCreateContextExt(OSMESA_RGBA, 24, 0, 0, nullptr);
  if (!p.context) throw std::runtime_error("OSMesa: cannot create a context");
  p.window.resize(static_cast<size_t>(camera.width) * camera.height * 4);
  if (!OSMesaMakeCurrent(p.context, p.window.data(), GL_UNSIGNED_BYTE, camera.width,
                         camera.height)) {
    OSMesaDestroyContext(p.context);
    throw std::runtime_error("OSMesa: cannot make the context current");
  }
  p.model = mj_copyModel(nullptr, scene_->model());
  p.model->vis.global.offwidth = camera.width;
  p.model->vis.global.offheight = camera.height;
  p.model->vis.quality.offsamples = multisample ? 4 : 0;
  p.model->cam_fovy[scene_->camera()] = camera.fovy_deg();
  p.data = mj_makeData(p.model);
  mjv_defaultScene(&p.scene);
  mjv_defaultCamera(&p.camera);
  mjv_defaultOption(&p.option);
  mjr_defaultContext(&p.render);
  p.option.geomgroup[3] = 0;  // the robot's own body
  mjv_makeScene(p.model, &p.scene, p.model->ngeom + 16);
  mjr_makeContext(p.model, &p.render, mjFONTSCALE_100);
  mjr_setBuffer(mjFB_OFFSCREEN, &p.render);
  if (p.render.currentBuffer != mjFB_OFFSCREEN)
    throw std::runtime_error("OSMesa: no offscreen buffer");
  p.camera.type = mjCAMERA_FIXED;
  p.camera.fixedcamid = scene_->camera();
  p.depth.resize(static_cast<size_t>(camera.width) * camera.height);
  p.znear = p.model->vis.map.znear * p.model->stat.extent;
  p.zfar = p.model->vis.map.zfar * p.model->stat.extent;
}

OsmesaRenderer::~OsmesaRenderer() {
  Impl& p = *impl_;
  OSMesaMakeCurrent(p.context, p.window.data(), GL_UNSIGNED_BYTE, camera_.width, camera_.height);
  mjr_freeContext(&p.render);
  mjv_freeScene(&p.scene);
  mj_deleteData(p.data);
  mj_deleteModel(p.model);
  OSMesaDestroyContext(p.context);
}

void OsmesaRenderer::Render(const Pose2& robot, DepthImage& out) {
  CameraPosition(robot);  // validates the pose
  Impl& p = *impl_;
  if (!OSMesaMakeCurrent(p.context, p.window.data(), GL_UNSIGNED_BYTE, camera_.width,
                         camera_.height)) {
    throw std::runtime_error("OSMesa: cannot make the context current");
  }
  p.data->qpos[scene_->joint_x()] = robot.x;
  p.data->qpos[scene_->joint_y()] = robot.y;
  p.data->qpos[scene_->joint_yaw()] = robot.yaw;
  mj_kinematics(p.model, p.data);
  mj_camlight(p.model, p.data);
  mjv_updateScene(p.model, p.data, &p.option, nullptr, &p.camera, mjCAT_ALL, &p.scene);
  const mjrRect viewport{0, 0, camera_.width, camera_.height};
  mjr_render(viewport, &p.scene, &p.render);
  mjr_readPixels(nullptr, p.depth.data(), viewport, &p.render);
  out.Resize(camera_.width, camera_.height);
  const double n = p.znear, f = p.zfar;
  for (int v = 0; v < camera_.height; ++v) {
    const float* src =
        &p.depth[static_cast<size_t>(camera_.height - 1 - v) * camera_.width];  // GL rows go up
    for (int u = 0; u < camera_.width; ++u) {
      const double d = src[u];
      const double z = d >= 1.0 ? f : n * f / (f - d * (f - n));
      out.at(u, v) = static_cast<float>(std::min(z, camera_.clip));
    }
  }
}

}  // namespace gnbench
