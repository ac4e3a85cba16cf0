#pragma once
// The flight log: one row per controller tick with ground truth (payload included), what the
// controller measured, what it estimated, the references, its command and status. One
// definition for `slung sim` (log.csv, the plant's truth) and `slung fly` (its log starts with
// these columns, the autopilot's estimate standing in for the truth), so it lives here, apart
// from the simulator.
#include <iosfwd>
#include <string>
#include <string_view>
#include <vector>

namespace slung::io {

/// One controller tick. World frame W (z up), SI units, angles in rad.
struct LogRow {
  double t = 0;
  // ground truth
  double x = 0, y = 0, z = 0, vx = 0, vy = 0, vz = 0;
  double roll = 0, pitch = 0, yaw = 0, p = 0, q = 0, r = 0;
  double payload_x = 0, payload_y = 0, payload_z = 0, payload_vx = 0, payload_vy = 0, payload_vz = 0;
  double phi_l = 0, theta_l = 0, dphi_l = 0, dtheta_l = 0;  ///< cable angles and rates
  double cable_tension = 0, cable_taut = 0;
  // measurements (what the controller saw)
  double meas_x = 0, meas_y = 0, meas_z = 0, meas_roll = 0, meas_pitch = 0, meas_yaw = 0;
  double meas_position_valid = 0, meas_attitude_valid = 0;
  // controller's estimates (NaN when it has none)
  double est_phi_l = 0, est_theta_l = 0;
  // references: the requested target and what the controller tracks now
  double target_x = 0, target_y = 0, target_z = 0;
  double ref_x = 0, ref_y = 0, ref_z = 0;
  // command to the flight controller and status
  double cmd_roll = 0, cmd_pitch = 0, cmd_yaw = 0, cmd_thrust = 0;
  double status = 0;  ///< control::Status as an integer; the CSV also writes its name
  double solve_time_us = 0;
  double plan_solve_time_ms = 0;  ///< generator plan adopted this tick: its wall time [ms], else 0
  // environment and actuators
  double wind_x = 0, wind_y = 0, wind_z = 0;
  double rotor0 = 0, rotor1 = 0, rotor2 = 0, rotor3 = 0;  ///< actual rotor thrusts [N]
};

/// Column names of the CSV, in order (status_name follows status).
const std::vector<std::string>& logColumns();

/// Writes the column names, comma-separated, without the line end.
void writeLogHeader(std::ostream& out);
/// Writes one row's cells (full precision, "nan" for NaN), without the line end. Allocates
/// nothing: `slung fly` writes a row every tick.
void writeLogRow(std::ostream& out, const LogRow& row);
/// Writes the header and the rows, one per line.
void writeLogCsv(std::ostream& out, const std::vector<LogRow>& rows);
/// Writes to a file; throws std::runtime_error when it cannot be written.
void writeLogCsv(const std::string& path, const std::vector<LogRow>& rows);

/// A CSV read back by column name (for `slung identify` and tests).
struct CsvTable {
  std::vector<std::string> columns;
  std::vector<std::vector<double>> data;  ///< data[column][row]; non-numbers read as NaN
  /// The column called `name`; throws std::runtime_error listing what is there if it is missing.
  const std::vector<double>& column(std::string_view name) const;
  bool has(std::string_view name) const;
  std::size_t rows() const { return data.empty() ? 0 : data.front().size(); }
};
/// Reads a CSV file with a header line; throws std::runtime_error naming the file and line.
CsvTable readCsv(const std::string& path);

}  // namespace slung::io
