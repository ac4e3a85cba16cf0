#pragma once
// OCP-QP problem files: the JSON format of the HPIPM comparison problems
// (data/qp/uav_payload_N100.json, installed as share/slung/qp/), read into slung::qp::OcpQp.
// A file holds one tracking MPC problem with time-invariant stages: "nx", "nu", "N", "x0",
// "A" [nx×nx], "B" [nx×nu], "b" [nx], "Q", "QN" [nx×nx], "R" [nu×nu], "xref" [nx],
// "uref" [nu], hard input bounds "idxbu", "lbu", "ubu", soft state bounds "idxbx_soft", "lbx",
// "ubx" with their weights "Zl", "Zu", "zl", "zu" (stages 1..N), optionally "index_base" (must
// be 0) and a "physics" block (m_uav, m_payload, cable_length, g, tau_attitude) from which the
// hover model can be rebuilt for another horizon.
//
// The file's objective  Σ_{k<N} ½(x_k−xref)ᵀQ(x_k−xref) + ½(u_k−uref)ᵀR(u_k−uref)
//                       + ½(x_N−xref)ᵀQN(x_N−xref) + slack terms
// becomes q = −Q·xref, r = −R·uref and OcpQp::constant = the ½·xrefᵀQ·xref, ½·urefᵀR·uref terms
// (k = 0 included), so OcpQpSolution::objective equals the file's "obj_full".
//
// Setup path only: everything here allocates and throws QpFileError. nlohmann-json stays out of
// this header.
#include "slung/qp/ocp_qp.hpp"

#include <Eigen/Core>

#include <stdexcept>
#include <string>
#include <vector>

namespace slung::io {

/// Every reading error. what() = "<file>: <key>: <message>" (key omitted when the whole file is
/// at fault, e.g. it cannot be opened or is not JSON).
class QpFileError : public std::runtime_error {
 public:
  QpFileError(std::string file, std::string key, std::string message);
  const std::string& file() const noexcept { return file_; }
  const std::string& key() const noexcept { return key_; }
  const std::string& message() const noexcept { return message_; }

 private:
  std::string file_, key_, message_;
};

/// Loads the problem file. horizon > 0 and ≠ the file's N rebuilds it for that horizon with
/// T = 2.5·2π·sqrt(l/g)/horizon (the file's Ts_formula) and the hover model of its "physics"
/// block rediscretised (qpFileHoverModel); 0 keeps the file's N and matrices.
qp::OcpQp loadQpProblem(const std::string& path, int horizon = 0);

/// The hover model of the file's "physics" block at step T [s] (0: the file's "Ts"): exact ZOH,
/// payload drag 0, the same attitude time constant on pitch and roll, F as the thrust deviation
/// from hover (so b = 0). A [12×12], B [12×3] in slung's state and input order.
struct QpHoverModel {
  Eigen::MatrixXd A, B;
  double T = 0.0;  ///< [s]
};
QpHoverModel qpFileHoverModel(const std::string& path, double T = 0.0);

/// A reference solution file (hpipm_solution_N100.json): the objective, HPIPM's iteration
/// count and the trajectories u_0..u_{N−1}, x_0..x_N and the soft slacks of stages 0..N.
struct QpReferenceSolution {
  double obj_full = 0.0;
  int iterations = 0;
  std::vector<Eigen::VectorXd> u, x, sl, su;
};
QpReferenceSolution loadQpReferenceSolution(const std::string& path);

/// The shipped reference problem, uav_payload_N100.json, looked up relative to `executable`
/// (../../data/qp: a build tree; ../share/slung/qp: an installed one), then under data/qp of
/// `source_dir` (the tree a program was built from, for build directories outside it) and of
/// the working directory. Returns "" when none exists.
std::string findReferenceQpProblem(const std::string& executable, const std::string& source_dir = "");

}  // namespace slung::io
