#include "slung/sim/render.hpp"

#include <GL/osmesa.h>
#include <lodepng.h>
#include <mujoco/mujoco.h>

#include <stdexcept>
#include <vector>

namespace slung::sim {

struct OffscreenRenderer::Impl {
  OSMesaContext gl = nullptr;
  std::vector<unsigned char> gl_buffer;  // OSMesa's colour buffer (RGBA)
  int width = 0, height = 0;
  mjvScene scene;
  mjvCamera camera;
  mjvOption option;
  mjrContext context;
  std::vector<unsigned char> rgb, flipped;
};

OffscreenRenderer::OffscreenRenderer(const Plant& plant, int width, int height)
    : impl_(std::make_unique<Impl>()) {
  Impl& r = *impl_;
  r.width = width;
  r.height = height;
  r.gl = OSMesaCreateContextExt(OSMESA_RGBA, 24, 8, 0, nullptr);
  if (!r.gl) throw std::runtime_error("render: OSMesa could not create an OpenGL context");
  r.gl_buffer.resize(static_cast<std::size_t>(width) * height * 4);
  if (!OSMesaMakeCurrent(r.gl, r.gl_buffer.data(), GL_UNSIGNED_BYTE, width, height)) {
    OSMesaDestroyContext(r.gl);
    throw std::runtime_error("render: OSMesa could not make its context current");
  }
  mjv_defaultScene(&r.scene);
  mjv_defaultCamera(&r.camera);
  mjv_defaultOption(&r.option);
  mjr_defaultContext(&r.context);
  mjv_makeScene(plant.model(), &r.scene, 2000);
  mjr_makeContext(plant.model(), &r.context, mjFONTSCALE_100);
  mjr_setBuffer(mjFB_OFFSCREEN, &r.context);
  if (r.context.currentBuffer != mjFB_OFFSCREEN) {
    throw std::runtime_error("render: MuJoCo's offscreen buffer is not available");
  }
  r.option.flags[mjVIS_TENDON] = 1;
  r.camera.type = mjCAMERA_TRACKING;
  r.camera.trackbodyid = mj_name2id(plant.model(), mjOBJ_BODY, "uav");
  r.camera.distance = 5.0 + 1.5 * plant.params().cable_length;
  r.camera.azimuth = 135.0;
  r.camera.elevation = -20.0;
  r.rgb.resize(static_cast<std::size_t>(width) * height * 3);
  r.flipped.resize(r.rgb.size());
}

OffscreenRenderer::~OffscreenRenderer() {
  mjr_freeContext(&impl_->context);
  mjv_freeScene(&impl_->scene);
  if (impl_->gl) OSMesaDestroyContext(impl_->gl);
}

void OffscreenRenderer::renderPng(const Plant& plant, const std::string& path) {
  Impl& r = *impl_;
  OSMesaMakeCurrent(r.gl, r.gl_buffer.data(), GL_UNSIGNED_BYTE, r.width, r.height);
  const mjrRect viewport{0, 0, r.width, r.height};
  mjv_updateScene(plant.model(), plant.data(), &r.option, nullptr, &r.camera, mjCAT_ALL, &r.scene);
  mjr_render(viewport, &r.scene, &r.context);
  mjr_readPixels(r.rgb.data(), nullptr, viewport, &r.context);
  // OpenGL's rows run bottom-up; PNG's top-down.
  const std::size_t row = static_cast<std::size_t>(r.width) * 3;
  for (int y = 0; y < r.height; ++y) {
    std::copy_n(r.rgb.data() + (r.height - 1 - y) * row, row, r.flipped.data() + y * row);
  }
  const unsigned err = lodepng_encode24_file(path.c_str(), r.flipped.data(),
                                             static_cast<unsigned>(r.width), static_cast<unsigned>(r.height));
  if (err) throw std::runtime_error("render: cannot write '" + path + "': " + lodepng_error_text(err));
}

}  // namespace slung::sim
