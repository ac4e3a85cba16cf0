// Headless rendering: one small frame through MuJoCo's offscreen renderer on OSMesa.
#include "slung/sim/render.hpp"

#include <gtest/gtest.h>
#include <lodepng.h>
#include <temp_file.hpp>

#include <algorithm>
#include <cstdio>
#include <string>

namespace slung::sim {
namespace {

TEST(Render, WritesAPngOfTheScene) {
  Plant plant(PlantParams{});
  OffscreenRenderer renderer(plant, 160, 120);
  const test::TempFile file("frame.png", "");  // per test and process; removed at the end
  const std::string& path = file.path();
  renderer.renderPng(plant, path);
  unsigned char* image = nullptr;
  unsigned w = 0, h = 0;
  ASSERT_EQ(lodepng_decode24_file(&image, &w, &h, path.c_str()), 0u);
  EXPECT_EQ(w, 160u);
  EXPECT_EQ(h, 120u);
  // Not a blank frame: the ground's checker and the vehicle give many distinct pixel values.
  const auto [lo, hi] = std::minmax_element(image, image + 3 * w * h);
  EXPECT_GT(*hi - *lo, 50);
  free(image);
}

}  // namespace
}  // namespace slung::sim
