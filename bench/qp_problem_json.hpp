#pragma once
// Reads the reference OCP-QP format of ../shared/bench/qp (tests/qp/data/uav_payload_N100.json):
// a tracking MPC problem of the hover model with hard input bounds and soft state bounds, and
// converts it to slung::qp::OcpQp. Header-only (nlohmann-json); used by `slung bench qp`, the
// Google Benchmarks and the qp tests. Not part of the core library (which depends on Eigen only).
//
// The file's objective  Σ_{k<N} ½(x_k−xref)ᵀQ(x_k−xref) + ½(u_k−uref)ᵀR(u_k−uref)
//                       + ½(x_N−xref)ᵀQN(x_N−xref) + slack terms
// becomes q = −Q·xref, r = −R·uref and OcpQp::constant = the ½·xrefᵀQ·xref, ½·urefᵀR·uref terms
// (k = 0 included), so OcpQpSolution::objective equals the file's "obj_full".
#include "slung/model/discretization.hpp"
#include "slung/model/linearization.hpp"
#include "slung/qp/ocp_qp.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

namespace slung::qp::json {

inline Eigen::MatrixXd matrix(const nlohmann::json& j) {
  const auto rows = static_cast<Eigen::Index>(j.size());
  const auto cols = rows ? static_cast<Eigen::Index>(j[0].size()) : 0;
  Eigen::MatrixXd m(rows, cols);
  for (Eigen::Index r = 0; r < rows; ++r) {
    if (static_cast<Eigen::Index>(j[r].size()) != cols)
      throw std::runtime_error("ragged matrix row " + std::to_string(r));
    for (Eigen::Index c = 0; c < cols; ++c) m(r, c) = j[r][c].get<double>();
  }
  return m;
}

inline Eigen::VectorXd vector(const nlohmann::json& j) {
  Eigen::VectorXd v(static_cast<Eigen::Index>(j.size()));
  for (Eigen::Index i = 0; i < v.size(); ++i) v[i] = j[i].get<double>();
  return v;
}

inline Eigen::VectorXi indices(const nlohmann::json& j) {
  Eigen::VectorXi v(static_cast<Eigen::Index>(j.size()));
  for (Eigen::Index i = 0; i < v.size(); ++i) v[i] = j[i].get<int>();
  return v;
}

inline nlohmann::json readFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open " + path);
  return nlohmann::json::parse(in);
}

/// The hover model of the file's "physics" block, exact ZOH at step T [s], F as thrust
/// deviation (so b = 0). Uses slung::model (hoverLinearization + Discretizer).
inline void hoverModel(const nlohmann::json& phys, double T, Eigen::MatrixXd& A,
                       Eigen::MatrixXd& B) {
  model::VehicleParams p;
  p.uav_mass = phys.at("m_uav").get<double>();
  p.payload_mass = phys.at("m_payload").get<double>();
  p.cable_length = phys.at("cable_length").get<double>();
  p.gravity = phys.at("g").get<double>();
  p.payload_drag = 0.0;
  p.pitch.time_constant = p.roll.time_constant = phys.at("tau_attitude").get<double>();
  model::LinearModel cont = model::hoverLinearization(p);
  cont.c.setZero();  // F is the deviation from hover: gravity's affine term cancels
  model::Discretizer<model::ix::N, model::iu::N> disc(cont, model::Discretization::ZeroOrderHold);
  model::DiscreteModel d;
  if (!disc.discretize(T, d)) throw std::runtime_error("discretisation failed");
  A = d.A;
  B = d.B;
}

/// Loads the problem. horizon > 0 with horizon ≠ the file's N rebuilds it for that horizon with
/// T = 2.5·2π·sqrt(l/g)/horizon (the file's Ts_formula) and the hover model rediscretised.
inline OcpQp loadProblem(const std::string& path, int horizon = 0) {
  const nlohmann::json j = readFile(path);
  if (j.value("index_base", 0) != 0) throw std::runtime_error(path + ": index_base must be 0");
  const int nx = j.at("nx").get<int>(), nu = j.at("nu").get<int>();
  int N = j.at("N").get<int>();
  Eigen::MatrixXd A = matrix(j.at("A")), B = matrix(j.at("B"));
  Eigen::VectorXd b = vector(j.at("b"));
  if (horizon > 0 && horizon != N) {
    const auto& phys = j.at("physics");
    const double l = phys.at("cable_length").get<double>(), g = phys.at("g").get<double>();
    N = horizon;
    hoverModel(phys, 2.5 * 2.0 * std::numbers::pi * std::sqrt(l / g) / N, A, B);
    b.setZero();
  }
  const Eigen::MatrixXd Q = matrix(j.at("Q")), R = matrix(j.at("R")), QN = matrix(j.at("QN"));
  const Eigen::VectorXd xref = vector(j.at("xref")), uref = vector(j.at("uref"));
  const Eigen::VectorXi idxbu = indices(j.at("idxbu")), idxs = indices(j.at("idxbx_soft"));
  const Eigen::VectorXd lbu = vector(j.at("lbu")), ubu = vector(j.at("ubu"));
  const Eigen::VectorXd lbx = vector(j.at("lbx")), ubx = vector(j.at("ubx"));
  const Eigen::VectorXd Zl = vector(j.at("Zl")), Zu = vector(j.at("Zu"));
  const Eigen::VectorXd zl = vector(j.at("zl")), zu = vector(j.at("zu"));

  OcpQpDims dims = OcpQpDims::uniform(N, nx, nu, static_cast<int>(idxbu.size()), 0, 0,
                                      static_cast<int>(idxs.size()));
  OcpQp qp(dims);
  qp.x0 = vector(j.at("x0"));
  qp.setTimeInvariant(A, B, b, Q, R, QN);
  qp.constant = 0.0;
  for (int k = 0; k <= N; ++k) {
    OcpQpStage& s = qp.stage[k];
    const Eigen::MatrixXd& Qk = k < N ? Q : QN;
    s.q = -Qk * xref;
    qp.constant += 0.5 * xref.dot(Qk * xref);
    if (k < N) {
      s.r = -R * uref;
      qp.constant += 0.5 * uref.dot(R * uref);
      s.bu.idx = idxbu;
      s.bu.lower = lbu;
      s.bu.upper = ubu;
    }
    if (k >= 1) {
      s.sx.idx = idxs;
      s.sx.lower = lbx;
      s.sx.upper = ubx;
      s.sx.Zl = Zl;
      s.sx.Zu = Zu;
      s.sx.zl = zl;
      s.sx.zu = zu;
    }
  }
  return qp;
}

/// The reference solution file (hpipm_solution_N100.json).
struct ReferenceSolution {
  double obj_full = 0.0;
  int iterations = 0;
  std::vector<Eigen::VectorXd> u, x, sl, su;
};

inline ReferenceSolution loadSolution(const std::string& path) {
  const nlohmann::json j = readFile(path);
  ReferenceSolution r;
  r.obj_full = j.at("obj_full").get<double>();
  r.iterations = j.value("iter", 0);
  for (const auto& v : j.at("u")) r.u.push_back(vector(v));
  for (const auto& v : j.at("x")) r.x.push_back(vector(v));
  for (const auto& v : j.at("sl")) r.sl.push_back(vector(v));
  for (const auto& v : j.at("su")) r.su.push_back(vector(v));
  return r;
}

}  // namespace slung::qp::json
