#include "slung/io/vehicle_yaml.hpp"

#include "slung/io/file_kind.hpp"
#include "slung/model/validation.hpp"

#include <filesystem>
#include <vector>

namespace slung::io {

YamlFile openVehicleFile(const std::string& path) {
  YamlFile file = YamlFile::load(path);
  const YamlMap root = file.root();
  requireFileKind(root, FileKind::Vehicle);
  root.allowOnly(std::vector<std::string_view>(kVehicleFileSections.begin(), kVehicleFileSections.end()));
  return file;
}

namespace {
model::InnerLoopAxis readAxis(const YamlMap& m) {
  m.allowOnly({"gain", "time_constant"});
  return {m.get<double>("gain"), m.get<double>("time_constant")};
}
}  // namespace

model::VehicleParams readVehicleParams(const YamlMap& v) {
  v.allowOnly({"uav_mass", "payload_mass", "cable_length", "payload_drag", "gravity", "rotor_count",
               "rotor_max_thrust", "pitch", "roll", "yaw"});
  model::VehicleParams p;
  p.uav_mass = v.get<double>("uav_mass");
  p.payload_mass = v.get<double>("payload_mass");
  p.cable_length = v.get<double>("cable_length");
  p.payload_drag = v.get<double>("payload_drag");
  p.gravity = v.get<double>("gravity");
  p.rotor_count = v.get<int>("rotor_count");
  p.rotor_max_thrust = v.get<double>("rotor_max_thrust");
  p.pitch = readAxis(v.map("pitch"));
  p.roll = readAxis(v.map("roll"));
  p.yaw = readAxis(v.map("yaw"));

  // Field paths of VehicleParams are the YAML key paths below `vehicle:`.
  if (const FieldErrors errors = model::validate(p); !errors.empty()) failValidation(v, errors);
  return p;
}

model::VehicleParams loadVehicleParams(const std::string& path) {
  return readVehicleParams(openVehicleFile(path).root().map("vehicle"));
}

std::string findDefaultVehicleFile(const std::string& source_dir, const std::string& executable) {
  namespace fs = std::filesystem;
  std::vector<fs::path> candidates;
  if (!source_dir.empty()) candidates.push_back(fs::path(source_dir) / "config" / "f450.yaml");
  if (!executable.empty()) {
    std::error_code ec;
    fs::path exe = fs::weakly_canonical(fs::path(executable), ec);
    if (ec) exe = fs::path(executable);
    const fs::path dir = exe.parent_path();
    candidates.push_back(dir / ".." / ".." / "config" / "f450.yaml");             // build/bin/slung
    candidates.push_back(dir / ".." / "share" / "slung" / "config" / "f450.yaml");  // installed
  }
  candidates.push_back(fs::path("config") / "f450.yaml");
  for (const auto& c : candidates) {
    std::error_code ec;
    if (fs::is_regular_file(c, ec)) return c.lexically_normal().string();
  }
  return "";
}

}  // namespace slung::io
