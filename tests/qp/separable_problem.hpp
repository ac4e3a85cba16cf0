#pragma once
// Test helper: independent random OCP-QPs (random_problem.hpp) embedded in one problem, the
// blocks' states and inputs scattered over the full index range.
#include "random_problem.hpp"
#include "slung/qp/ocp_qp.hpp"

#include <algorithm>
#include <numeric>
#include <random>
#include <vector>

namespace slung::qp::test {

struct Block {
  int nx, nu;
  Bounds bounds;
};

/// Embeds independent random problems (one per block) into one problem, the blocks' states and
/// inputs scattered over the full index range by a seeded permutation; bound rows keep their
/// order per kind (hard u, hard x, soft u, soft x), block after block.
inline OcpQp separableProblem(int N, const std::vector<Block>& blocks, unsigned seed) {
  std::vector<OcpQp> parts;
  int nx = 0, nu = 0;
  for (std::size_t b = 0; b < blocks.size(); ++b) {
    parts.push_back(test::randomProblem(N, blocks[b].nx, blocks[b].nu, blocks[b].bounds,
                                        seed * 31u + static_cast<unsigned>(b)));
    nx += blocks[b].nx;
    nu += blocks[b].nu;
  }
  std::mt19937 rng(seed);
  std::vector<int> px(static_cast<std::size_t>(nx)), pu(static_cast<std::size_t>(nu));
  std::iota(px.begin(), px.end(), 0);
  std::iota(pu.begin(), pu.end(), 0);
  std::shuffle(px.begin(), px.end(), rng);
  std::shuffle(pu.begin(), pu.end(), rng);
  OcpQpDims d;
  d.N = N;
  d.nx = nx;
  d.nu = nu;
  for (auto* v : {&d.nbu, &d.nbx, &d.nsu, &d.nsx}) v->assign(static_cast<std::size_t>(N + 1), 0);
  for (const OcpQp& p : parts)
    for (int k = 0; k <= N; ++k) {
      d.nbu[k] += p.dims.nbu[k];
      d.nbx[k] += p.dims.nbx[k];
      d.nsu[k] += p.dims.nsu[k];
      d.nsx[k] += p.dims.nsx[k];
    }
  OcpQp qp(d);
  std::vector<int> rbu(N + 1, 0), rbx(N + 1, 0), rsu(N + 1, 0), rsx(N + 1, 0);
  int ox = 0, ou = 0;
  for (const OcpQp& p : parts) {
    const int bx = p.dims.nx, bu = p.dims.nu;
    auto X = [&](int i) { return px[ox + i]; };
    auto U = [&](int i) { return pu[ou + i]; };
    for (int i = 0; i < bx; ++i) qp.x0[X(i)] = p.x0[i];
    qp.constant += p.constant;
    for (int k = 0; k <= N; ++k) {
      const OcpQpStage& s = p.stage[k];
      OcpQpStage& f = qp.stage[k];
      for (int i = 0; i < bx; ++i) {
        f.q[X(i)] = s.q[i];
        for (int j = 0; j < bx; ++j) f.Q(X(i), X(j)) = s.Q(i, j);
      }
      if (k < N) {
        for (int i = 0; i < bx; ++i) {
          f.b[X(i)] = s.b[i];
          for (int j = 0; j < bx; ++j) f.A(X(i), X(j)) = s.A(i, j);
          for (int j = 0; j < bu; ++j) f.B(X(i), U(j)) = s.B(i, j);
        }
        for (int i = 0; i < bu; ++i) {
          f.r[U(i)] = s.r[i];
          for (int j = 0; j < bu; ++j) f.R(U(i), U(j)) = s.R(i, j);
          for (int j = 0; j < bx; ++j) f.S(U(i), X(j)) = s.S(i, j);
        }
      }
      auto hard = [](const HardBox& from, HardBox& to, int& row, auto map) {
        for (Eigen::Index j = 0; j < from.idx.size(); ++j, ++row) {
          to.idx[row] = map(from.idx[j]);
          to.lower[row] = from.lower[j];
          to.upper[row] = from.upper[j];
        }
      };
      auto soft = [](const SoftBox& from, SoftBox& to, int& row, auto map) {
        for (Eigen::Index j = 0; j < from.idx.size(); ++j, ++row) {
          to.idx[row] = map(from.idx[j]);
          to.lower[row] = from.lower[j];
          to.upper[row] = from.upper[j];
          to.Zl[row] = from.Zl[j];
          to.Zu[row] = from.Zu[j];
          to.zl[row] = from.zl[j];
          to.zu[row] = from.zu[j];
        }
      };
      hard(s.bu, f.bu, rbu[k], U);
      hard(s.bx, f.bx, rbx[k], X);
      soft(s.su, f.su, rsu[k], U);
      soft(s.sx, f.sx, rsx[k], X);
    }
    ox += bx;
    ou += bu;
  }
  return qp;
}

}  // namespace slung::qp::test
