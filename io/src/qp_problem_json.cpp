// OCP-QP problem files (see qp_problem_json.hpp): JSON → slung::qp::OcpQp, with every field's
// shape checked against nx, nu before it reaches the solver's data.
#include "slung/io/qp_problem_json.hpp"

#include "slung/model/discretization.hpp"
#include "slung/model/linearization.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <utility>

namespace slung::io {

QpFileError::QpFileError(std::string file, std::string key, std::string message)
    : std::runtime_error(file + ": " + (key.empty() ? "" : key + ": ") + message),
      file_(std::move(file)),
      key_(std::move(key)),
      message_(std::move(message)) {}

namespace {

using nlohmann::json;

// One parsed file: typed, shape-checked access to its keys, each error naming file and key.
class Reader {
 public:
  explicit Reader(std::string path) : path_(std::move(path)) {
    std::ifstream in(path_);
    if (!in) throw QpFileError(path_, "", "cannot open");
    try {
      root_ = json::parse(in);
    } catch (const json::parse_error& e) {
      throw QpFileError(path_, "", std::string("not valid JSON: ") + e.what());
    }
    if (!root_.is_object()) throw QpFileError(path_, "", "expected a JSON object at the top");
  }

  const json& at(const json& obj, const std::string& key, const std::string& where) const {
    const auto it = obj.find(key);
    if (it == obj.end()) throw QpFileError(path_, where.empty() ? key : where + "." + key, "missing");
    return *it;
  }
  const json& at(const std::string& key) const { return at(root_, key, ""); }
  bool has(const std::string& key) const { return root_.contains(key); }

  double number(const json& v, const std::string& key) const {
    if (!v.is_number()) throw QpFileError(path_, key, "expected a number, got " + v.dump());
    return v.get<double>();
  }
  double number(const std::string& key) const { return number(at(key), key); }

  int integer(const std::string& key, int min) const {
    const json& v = at(key);
    if (!v.is_number_integer())
      throw QpFileError(path_, key, "expected an integer, got " + v.dump());
    const auto i = v.get<long long>();
    if (i < min || i > 1000000)
      throw QpFileError(path_, key, std::to_string(i) + " is out of range [" +
                                        std::to_string(min) + ", 1000000]");
    return static_cast<int>(i);
  }

  Eigen::VectorXd vector(const std::string& key, Eigen::Index n) const {
    return vectorOf(at(key), key, n);
  }
  Eigen::VectorXd vectorOf(const json& v, const std::string& key, Eigen::Index n) const {
    if (!v.is_array()) throw QpFileError(path_, key, "expected an array of numbers");
    if (n >= 0 && static_cast<Eigen::Index>(v.size()) != n)
      throw QpFileError(path_, key, "has " + std::to_string(v.size()) + " elements, expected " +
                                        std::to_string(n));
    Eigen::VectorXd out(static_cast<Eigen::Index>(v.size()));
    for (Eigen::Index i = 0; i < out.size(); ++i)
      out[i] = number(v[static_cast<std::size_t>(i)], key + "[" + std::to_string(i) + "]");
    return out;
  }

  Eigen::MatrixXd matrix(const std::string& key, Eigen::Index rows, Eigen::Index cols) const {
    const json& v = at(key);
    if (!v.is_array() || static_cast<Eigen::Index>(v.size()) != rows)
      throw QpFileError(path_, key, "expected " + std::to_string(rows) + " rows of " +
                                        std::to_string(cols) + " numbers");
    Eigen::MatrixXd m(rows, cols);
    for (Eigen::Index r = 0; r < rows; ++r)
      m.row(r) = vectorOf(v[static_cast<std::size_t>(r)], key + "[" + std::to_string(r) + "]", cols)
                     .transpose();
    return m;
  }

  // Bound indices: integers in [0, n).
  Eigen::VectorXi indices(const std::string& key, int n) const {
    const json& v = at(key);
    if (!v.is_array()) throw QpFileError(path_, key, "expected an array of indices");
    Eigen::VectorXi out(static_cast<Eigen::Index>(v.size()));
    for (Eigen::Index i = 0; i < out.size(); ++i) {
      const json& e = v[static_cast<std::size_t>(i)];
      const std::string k = key + "[" + std::to_string(i) + "]";
      if (!e.is_number_integer()) throw QpFileError(path_, k, "expected an integer, got " + e.dump());
      const auto j = e.get<long long>();
      if (j < 0 || j >= n)
        throw QpFileError(path_, k, std::to_string(j) + " is out of range [0, " +
                                        std::to_string(n - 1) + "]");
      out[i] = static_cast<int>(j);
    }
    return out;
  }

  const std::string& path() const { return path_; }
  const json& root() const { return root_; }

 private:
  std::string path_;
  json root_;
};

model::VehicleParams physicsOf(const Reader& f) {
  const json& phys = f.at("physics");
  auto get = [&](const char* key, double min) {
    const std::string k = std::string("physics.") + key;
    const double v = f.number(f.at(phys, key, "physics"), k);
    if (!(v > min) || !std::isfinite(v))
      throw QpFileError(f.path(), k, std::to_string(v) + " is out of range: must be > " +
                                         std::to_string(min));
    return v;
  };
  model::VehicleParams p;
  p.uav_mass = get("m_uav", 0.0);
  p.payload_mass = get("m_payload", 0.0);
  p.cable_length = get("cable_length", 0.0);
  p.gravity = get("g", 0.0);
  p.payload_drag = 0.0;
  p.pitch.time_constant = p.roll.time_constant = get("tau_attitude", 0.0);
  return p;
}

QpHoverModel hoverModel(const Reader& f, double T) {
  const model::VehicleParams p = physicsOf(f);
  model::LinearModel cont = model::hoverLinearization(p);
  cont.c.setZero();  // F is the deviation from hover: gravity's affine term cancels
  model::Discretizer<model::ix::N, model::iu::N> disc(cont, model::Discretization::ZeroOrderHold);
  model::DiscreteModel d;
  if (!disc.discretize(T, d))
    throw QpFileError(f.path(), "physics", "the hover model could not be discretised at T = " +
                                               std::to_string(T) + " s");
  return {d.A, d.B, T};
}

}  // namespace

QpHoverModel qpFileHoverModel(const std::string& path, double T) {
  const Reader f(path);
  if (T == 0.0) T = f.number("Ts");
  if (!(T > 0.0) || !std::isfinite(T))
    throw QpFileError(path, "Ts", std::to_string(T) + " is out of range: must be > 0 s");
  return hoverModel(f, T);
}

qp::OcpQp loadQpProblem(const std::string& path, int horizon) {
  const Reader f(path);
  if (f.has("index_base") && f.integer("index_base", 0) != 0)
    throw QpFileError(path, "index_base", "must be 0");
  const int nx = f.integer("nx", 1), nu = f.integer("nu", 1);
  int N = f.integer("N", 1);
  Eigen::MatrixXd A = f.matrix("A", nx, nx), B = f.matrix("B", nx, nu);
  Eigen::VectorXd b = f.vector("b", nx);
  if (horizon > 0 && horizon != N) {
    const json& phys = f.at("physics");
    const double l = f.number(f.at(phys, "cable_length", "physics"), "physics.cable_length");
    const double g = f.number(f.at(phys, "g", "physics"), "physics.g");
    N = horizon;
    const QpHoverModel m = hoverModel(f, 2.5 * 2.0 * std::numbers::pi * std::sqrt(l / g) / N);
    if (m.A.rows() != nx || m.B.cols() != nu)
      throw QpFileError(path, "physics", "the hover model has nx = 12, nu = 3; the file has nx = " +
                                             std::to_string(nx) + ", nu = " + std::to_string(nu));
    A = m.A;
    B = m.B;
    b.setZero();
  }
  const Eigen::MatrixXd Q = f.matrix("Q", nx, nx), R = f.matrix("R", nu, nu);
  const Eigen::MatrixXd QN = f.matrix("QN", nx, nx);
  const Eigen::VectorXd xref = f.vector("xref", nx), uref = f.vector("uref", nu);
  const Eigen::VectorXi idxbu = f.indices("idxbu", nu), idxs = f.indices("idxbx_soft", nx);
  const Eigen::Index nbu = idxbu.size(), ns = idxs.size();
  const Eigen::VectorXd lbu = f.vector("lbu", nbu), ubu = f.vector("ubu", nbu);
  const Eigen::VectorXd lbx = f.vector("lbx", ns), ubx = f.vector("ubx", ns);
  const Eigen::VectorXd Zl = f.vector("Zl", ns), Zu = f.vector("Zu", ns);
  const Eigen::VectorXd zl = f.vector("zl", ns), zu = f.vector("zu", ns);

  qp::OcpQpDims dims = qp::OcpQpDims::uniform(N, nx, nu, static_cast<int>(nbu), 0, 0,
                                              static_cast<int>(ns));
  qp::OcpQp qp(dims);
  qp.x0 = f.vector("x0", nx);
  qp.setTimeInvariant(A, B, b, Q, R, QN);
  qp.constant = 0.0;
  for (int k = 0; k <= N; ++k) {
    qp::OcpQpStage& s = qp.stage[k];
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

QpReferenceSolution loadQpReferenceSolution(const std::string& path) {
  const Reader f(path);
  QpReferenceSolution r;
  r.obj_full = f.number("obj_full");
  r.iterations = f.has("iter") ? f.integer("iter", 0) : 0;
  auto list = [&](const char* key, std::vector<Eigen::VectorXd>& out) {
    const json& v = f.at(key);
    if (!v.is_array()) throw QpFileError(path, key, "expected an array of vectors");
    for (std::size_t i = 0; i < v.size(); ++i)
      out.push_back(f.vectorOf(v[i], std::string(key) + "[" + std::to_string(i) + "]", -1));
  };
  list("u", r.u);
  list("x", r.x);
  list("sl", r.sl);
  list("su", r.su);
  return r;
}

std::string findReferenceQpProblem(const std::string& executable, const std::string& source_dir) {
  namespace fs = std::filesystem;
  const char* name = "uav_payload_N100.json";
  std::vector<fs::path> candidates;
  if (!executable.empty()) {
    std::error_code ec;
    fs::path exe = fs::weakly_canonical(fs::path(executable), ec);
    if (ec) exe = fs::path(executable);
    const fs::path dir = exe.parent_path();
    candidates.push_back(dir / ".." / ".." / "data" / "qp" / name);          // build/bin/slung
    candidates.push_back(dir / ".." / "share" / "slung" / "qp" / name);      // installed
  }
  if (!source_dir.empty()) candidates.push_back(fs::path(source_dir) / "data" / "qp" / name);
  candidates.push_back(fs::path("data") / "qp" / name);
  for (const auto& c : candidates) {
    std::error_code ec;
    // Lexically normal first: a ".." after a missing directory would not resolve.
    const fs::path p = c.lexically_normal();
    if (fs::is_regular_file(p, ec)) return p.string();
  }
  return "";
}

}  // namespace slung::io
