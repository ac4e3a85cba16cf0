// Built against the installed package: uses the core library through find_package(slung).
#include <slung/model/vehicle_params.hpp>

#include <cstdio>

int main() {
  slung::model::VehicleParams p;
  std::printf("consumer: hover thrust %.4f N\n", p.hoverThrust());
  return p.hoverThrust() > 0.0 ? 0 : 1;
}
