#include "slung/io/flight_log.hpp"

#include "slung/control/controller.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <utility>

namespace slung::io {
namespace {

struct Column {
  const char* name;
  double LogRow::*member;
};

#define SLUNG_COL(m) Column{#m, &LogRow::m}
const Column kColumns[] = {
    SLUNG_COL(t), SLUNG_COL(x), SLUNG_COL(y), SLUNG_COL(z), SLUNG_COL(vx), SLUNG_COL(vy),
    SLUNG_COL(vz), SLUNG_COL(roll), SLUNG_COL(pitch), SLUNG_COL(yaw), SLUNG_COL(p), SLUNG_COL(q),
    SLUNG_COL(r), SLUNG_COL(payload_x), SLUNG_COL(payload_y), SLUNG_COL(payload_z),
    SLUNG_COL(payload_vx), SLUNG_COL(payload_vy), SLUNG_COL(payload_vz), SLUNG_COL(phi_l),
    SLUNG_COL(theta_l), SLUNG_COL(dphi_l), SLUNG_COL(dtheta_l), SLUNG_COL(cable_tension),
    SLUNG_COL(cable_taut), SLUNG_COL(meas_x), SLUNG_COL(meas_y), SLUNG_COL(meas_z),
    SLUNG_COL(meas_roll), SLUNG_COL(meas_pitch), SLUNG_COL(meas_yaw),
    SLUNG_COL(meas_position_valid), SLUNG_COL(meas_attitude_valid), SLUNG_COL(est_phi_l),
    SLUNG_COL(est_theta_l), SLUNG_COL(target_x), SLUNG_COL(target_y), SLUNG_COL(target_z),
    SLUNG_COL(ref_x), SLUNG_COL(ref_y), SLUNG_COL(ref_z), SLUNG_COL(cmd_roll),
    SLUNG_COL(cmd_pitch), SLUNG_COL(cmd_yaw), SLUNG_COL(cmd_thrust), SLUNG_COL(status),
    SLUNG_COL(solve_time_us), SLUNG_COL(plan_solve_time_ms), SLUNG_COL(wind_x), SLUNG_COL(wind_y), SLUNG_COL(wind_z),
    SLUNG_COL(rotor0), SLUNG_COL(rotor1), SLUNG_COL(rotor2), SLUNG_COL(rotor3)};
#undef SLUNG_COL

void writeNumber(std::ostream& out, double v) {
  if (std::isnan(v)) { out << "nan"; return; }
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  out << buf;
}

}  // namespace

const std::vector<std::string>& logColumns() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n;
    for (const auto& c : kColumns) {
      n.emplace_back(c.name);
      if (std::string_view(c.name) == "status") n.emplace_back("status_name");
    }
    return n;
  }();
  return names;
}

void writeLogHeader(std::ostream& out) {
  const auto& names = logColumns();
  for (std::size_t i = 0; i < names.size(); ++i) out << (i ? "," : "") << names[i];
}

void writeLogRow(std::ostream& out, const LogRow& row) {
  bool first = true;
  for (const auto& c : kColumns) {
    if (!first) out << ',';
    first = false;
    writeNumber(out, row.*c.member);
    if (c.member == &LogRow::status) {
      out << ',' << control::toString(static_cast<control::Status>(static_cast<int>(row.status)));
    }
  }
}

void writeLogCsv(std::ostream& out, const std::vector<LogRow>& rows) {
  writeLogHeader(out);
  out << '\n';
  for (const auto& row : rows) {
    writeLogRow(out, row);
    out << '\n';
  }
}

void writeLogCsv(const std::string& path, const std::vector<LogRow>& rows) {
  std::ofstream f(path);
  if (!f) throw std::runtime_error("cannot write the log '" + path + "'");
  writeLogCsv(f, rows);
  if (!f) throw std::runtime_error("writing the log '" + path + "' failed");
}

bool CsvTable::has(std::string_view name) const {
  for (const auto& c : columns) if (c == name) return true;
  return false;
}

const std::vector<double>& CsvTable::column(std::string_view name) const {
  for (std::size_t i = 0; i < columns.size(); ++i) {
    if (columns[i] == name) return data[i];
  }
  std::string have;
  for (const auto& c : columns) have += (have.empty() ? "" : ", ") + c;
  throw std::runtime_error("the log has no column '" + std::string(name) + "' (columns: " + have + ")");
}

CsvTable readCsv(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw std::runtime_error("cannot open '" + path + "'");
  CsvTable table;
  std::string line;
  if (!std::getline(f, line)) throw std::runtime_error("'" + path + "' is empty: expected a CSV header line");
  {
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) table.columns.push_back(cell);
  }
  table.data.assign(table.columns.size(), {});
  std::size_t line_no = 1;
  while (std::getline(f, line)) {
    ++line_no;
    if (line.empty()) continue;
    std::size_t col = 0, pos = 0;
    while (true) {
      const std::size_t end = line.find(',', pos);
      const std::string_view cell(line.data() + pos, (end == std::string::npos ? line.size() : end) - pos);
      if (col >= table.columns.size()) {
        throw std::runtime_error(path + ":" + std::to_string(line_no) + ": more cells than the " +
                                 std::to_string(table.columns.size()) + " header columns");
      }
      double v = std::numeric_limits<double>::quiet_NaN();
      std::from_chars(cell.data(), cell.data() + cell.size(), v);
      table.data[col].push_back(v);
      ++col;
      if (end == std::string::npos) break;
      pos = end + 1;
    }
    if (col != table.columns.size()) {
      throw std::runtime_error(path + ":" + std::to_string(line_no) + ": " + std::to_string(col) +
                               " cells, the header has " + std::to_string(table.columns.size()));
    }
  }
  return table;
}

}  // namespace slung::io
