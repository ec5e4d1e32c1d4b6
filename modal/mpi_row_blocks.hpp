// The checks and projections of the modal stage over the ranks (docs/formulation.md §2.7, eq. 2.7g): the
// model's DOFs in P contiguous blocks of rows, rank r holding the modes' rows of its block I_r and of their
// neighbours J_r ⊇ I_r through the FE matrices (the columns of those rows), and each matrix's principal
// submatrix on J_r, so that its rows I_r of A Φ are exact. Every sum over the DOFs of the quality check
// (eq. 2.7a) and of the projections ΦᵀAΦ (eq. 2.7) is then the sum of the ranks' sums over their blocks
// (eq. 2.7g): n m² / P flops per rank instead of n m² on rank 0.
#pragma once

#include <mpi.h>

#include <Eigen/Dense>
#include <Eigen/Sparse>
#include <vector>

#include "modal/eigensolver.hpp"

namespace railmodal::modal::mpi {

class RowBlocks {
 public:
  // Collective on `communicator`: every rank gives the same FE matrices (n x n: those to be projected and the
  // pencil of the check), rank 0 the modes (n x m; the other ranks' `modes` is not read), which it sends out
  // by blocks. A rank waits for rank 0 without polling.
  RowBlocks(MPI_Comm communicator, std::vector<const Eigen::SparseMatrix<double>*> matrices,
            const EigenPairs& modes);
  RowBlocks(const RowBlocks&) = delete;
  RowBlocks& operator=(const RowBlocks&) = delete;

  // Collective: mode_quality of the modes for the pencil (stiffness, mass), two of the matrices given, each
  // rank its block's sums; the same result on every rank.
  ModeQuality quality(const Eigen::SparseMatrix<double>& stiffness, const Eigen::SparseMatrix<double>& mass,
                      const Eigen::MatrixXd& rigid_fields) const;

  // On rank 0: Φ_Jᵀ A Φ_J over a quadrature (project_sparse) for one of the matrices, the other ranks told to
  // add their blocks' sums (they serve() meanwhile).
  SparseProjection projection() const;
  // On rank 0: the other ranks leave serve().
  void stop() const;
  // On the other ranks: rank 0's projections, until it stops.
  void serve() const;

 private:
  struct Request;
  Eigen::MatrixXd project_block(const Request& request) const;
  int index_of(const Eigen::SparseMatrix<double>& a) const;

  MPI_Comm communicator_ = MPI_COMM_NULL;
  int rank_ = 0, size_ = 1;
  std::vector<const Eigen::SparseMatrix<double>*> matrices_;
  std::vector<double> one_norms_;  // of each whole matrix
  std::vector<Symmetry> symmetries_;
  Eigen::Index begin_ = 0, count_ = 0;               // this rank's rows I_r
  std::vector<Eigen::Index> neighbourhood_;          // J_r, ascending: the rows held
  Eigen::Index own_offset_ = 0;                      // the position of I_r in J_r
  std::vector<Eigen::SparseMatrix<double>> blocks_;  // A(J_r, J_r) of each matrix
  EigenPairs modes_;                                 // ω and Φ(J_r, :)
};

}  // namespace railmodal::modal::mpi
