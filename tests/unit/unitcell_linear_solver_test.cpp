// The unit cell's sparse solver gives the same bits when load cases solve on several threads at
// once as when one solves alone (docs/unitcell.md, Threads).
#include <gtest/gtest.h>

#include <Eigen/SparseCore>
#include <cmath>
#include <cstring>
#include <vector>

#include "unitcell/linear_solver.hpp"

using micpdem::unitcell::SparseSolver;

namespace {

// 27-point stencil on an n^3 grid (the pattern of trilinear hexahedra): diagonal 26.5, -1 to
// every neighbour, so diagonally dominant and symmetric positive definite. Three-dimensional and
// connected enough that CHOLMOD keeps METIS's ordering over AMD's, as on the unit cell.
Eigen::SparseMatrix<double> grid_matrix(int n) {
  const auto index = [n](int i, int j, int k) { return (i * n + j) * n + k; };
  std::vector<Eigen::Triplet<double>> entries;
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      for (int k = 0; k < n; ++k) {
        for (int di = -1; di <= 1; ++di) {
          for (int dj = -1; dj <= 1; ++dj) {
            for (int dk = -1; dk <= 1; ++dk) {
              const int i2 = i + di, j2 = j + dj, k2 = k + dk;
              if (i2 < 0 || j2 < 0 || k2 < 0 || i2 >= n || j2 >= n || k2 >= n) continue;
              const bool centre = di == 0 && dj == 0 && dk == 0;
              entries.emplace_back(index(i, j, k), index(i2, j2, k2), centre ? 26.5 : -1.0);
            }
          }
        }
      }
    }
  }
  Eigen::SparseMatrix<double> a(n * n * n, n * n * n);
  a.setFromTriplets(entries.begin(), entries.end());
  a.makeCompressed();
  return a;
}

Eigen::VectorXd solve_fresh(const Eigen::SparseMatrix<double>& a, const Eigen::VectorXd& b) {
  SparseSolver solver;  // a new one each time: analysis (ordering) included
  EXPECT_TRUE(solver.factorize(a));
  return solver.solve(b);
}

bool same_bits(const Eigen::VectorXd& x, const Eigen::VectorXd& y) {
  return x.size() == y.size() &&
         std::memcmp(x.data(), y.data(), sizeof(double) * static_cast<std::size_t>(x.size())) == 0;
}

}  // namespace

// METIS (which CHOLMOD's analysis calls) keeps one random-number state for the process. Without
// the solver's ordering lock, 11 or 12 of the 12 concurrent solves here differed from the serial
// one in each of 3 runs (their factors' nonzero counts too), and the unit cell's peaks differed
// from the 14th digit on in 4 of 6 runs of two cases on two threads.
TEST(UnitCellSparseSolver, ConcurrentSolvesGiveTheBitsOfASerialSolve) {
  const Eigen::SparseMatrix<double> a = grid_matrix(20);
  Eigen::VectorXd b(a.rows());
  for (Eigen::Index i = 0; i < b.size(); ++i) b[i] = std::sin(0.37 * static_cast<double>(i));
  const Eigen::VectorXd reference = solve_fresh(a, b);
  ASSERT_LT((a * reference - b).norm(), 1e-10 * b.norm());

  constexpr int kThreads = 2, kRepeats = 6;
  std::vector<int> mismatches(kThreads, 0);
#pragma omp parallel num_threads(kThreads)
  {
#pragma omp for schedule(static, 1)
    for (int t = 0; t < kThreads; ++t) {
      for (int r = 0; r < kRepeats; ++r) {
        if (!same_bits(solve_fresh(a, b), reference)) ++mismatches[t];
      }
    }
  }
  for (int t = 0; t < kThreads; ++t) {
    EXPECT_EQ(mismatches[t], 0) << "thread " << t << ": " << mismatches[t] << " of " << kRepeats
                                << " concurrent solves differ from the serial one in some bit";
  }
}
