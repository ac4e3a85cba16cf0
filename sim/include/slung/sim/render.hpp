#pragma once
// Headless pictures of the plant through MuJoCo's offscreen renderer on an OSMesa (software
// OpenGL) context: no display, no GPU needed.
#include "slung/sim/plant.hpp"

#include <memory>
#include <string>

namespace slung::sim {

class OffscreenRenderer {
 public:
  /// Creates the GL context and MuJoCo's render context for the plant's model (width × height
  /// pixels). Throws std::runtime_error if OSMesa or MuJoCo's renderer cannot start.
  OffscreenRenderer(const Plant& plant, int width = 960, int height = 540);
  ~OffscreenRenderer();
  OffscreenRenderer(const OffscreenRenderer&) = delete;
  OffscreenRenderer& operator=(const OffscreenRenderer&) = delete;

  /// Renders the plant's current state, camera following the UAV from the side-behind,
  /// and writes a PNG. Throws std::runtime_error if the file cannot be written.
  void renderPng(const Plant& plant, const std::string& path);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace slung::sim
