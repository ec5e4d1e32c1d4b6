//                 railmodal-eigs: base modes and reduced model of the rail
//
// Sample runs:
//   railmodal-eigs --fe beam.fe.h5 --modes 200 -o beam.modes.h5
//   railmodal-eigs --fe beam.fe.h5 --max-frequency 5000 -o beam.modes.h5
//   railmodal-eigs --fe beam.fe.h5 --modes 50 --modal-damping 0.01 -o beam.modes.h5
//   railmodal-eigs --fe rail.fe.h5 --modes 2000 --solver slicing --slice-modes 120 -o rail.modes.h5
//   railmodal-eigs --fe rail.fe.h5 --modes 500 --solver slicing --lanczos arpack -o rail.modes.h5
//   railmodal-eigs --fe rail.fe.h5 --modes 500 --symmetry none -o rail.modes.h5
//   railmodal-eigs --fe wheelset.fe.h5 --modes 400 --base free -o wheelset-free.modes.h5
//   mpirun -np 4 build/bin/mpi/railmodal-eigs --fe rail.fe.h5 --modes 2000 --solver slicing -o rail.modes.h5
//   mpirun -np 8 build/bin/mpi/railmodal-eigs --fe rail.fe.h5 --modes 2000 --ranks-per-slice 4 -o
//   rail.modes.h5
//
// Description: the base modes (K + Kw) φ = ω² M φ of a moving-frame FE model
// (docs/formulation.md §2, eq. 2.6), M-normalised and ascending, each checked
// by its backward error and the set by its M-orthonormality, and their
// projection: ΦᵀGΦ, ΦᵀAΦ, ΦᵀCwΦ, ΦᵀKcwΦ, the mode rows at the contact and
// output DOFs, modal damping ζ (eq. 2.7). The reduced model of the first m
// modes is the leading block of what is stored (eq. 2.8). Writes
// railmodal.modes (docs/artifacts.md). Solver: dense for small models,
// spectrum-slicing shift-invert Lanczos with inertia counts (eqs. 2.6a–2.6f)
// for large ones (--solver auto picks by the DOF count); a mirror-symmetric rail by symmetry class
// (eq. 2.6i). Zero-frequency modes are classified by their null-vector backward error and rigid-body
// content (eqs. 2.7b–2.7d): rigid-body modes are stored as such, any other zero mode (a mechanism) fails.
// --base free solves K φ = ω² M φ instead (a free wheelset's six rigid-body modes) and stores ΦᵀKwΦ, the
// suspension (or bed) as a projected coupling stiffness (eq. 2.8a).
// Built with RAILMODAL_WITH_MPI (build/bin/mpi/railmodal-eigs, the same options): the slicing solver's
// symmetry classes and slices over the MPI ranks (modal/mpi_slicing.hpp), the modes merged on rank 0, the
// checks and projections by blocks of rows over the ranks (modal/mpi_row_blocks.hpp), the artifact written
// by rank 0; a dense solve on rank 0 alone. A failure on any rank ends the job (MPI_Abort).
// --ranks-per-slice G: groups of G ranks, each factorising its slices' pencils with the distributed MUMPS
// (eq. 2.6o), when one factorisation does not fit one rank's memory.
#include <algorithm>
#include <memory>
#include <numbers>
#include <string>

#include "common/error.hpp"
#include "common/log.hpp"
#include "common/option_checks.hpp"
#include "common/stage_tool.hpp"
#include "modal/blas.hpp"
#include "modal/eigensolver.hpp"
#include "modal/fe_model.hpp"
#include "modal/mirror_split_eigensolver.hpp"
#include "modal/reduced_model.hpp"
#include "modal/slicing_eigensolver.hpp"
#ifdef RAILMODAL_WITH_MPI
#include <optional>
#include <vector>

#include "modal/mpi_row_blocks.hpp"
#include "modal/mpi_slicing.hpp"
#endif

namespace {

// Above this many DOFs the dense solve (O(n³), n² memory) loses to slicing.
constexpr Eigen::Index kAutoSlicingDofs = 3000;

bool uses_slicing(const std::string& name, Eigen::Index dofs) {
  return name == "slicing" || (name == "auto" && dofs > kAutoSlicingDofs);
}

std::unique_ptr<railmodal::modal::SymmetricEigensolver> make_solver(
    const std::string& name, Eigen::Index dofs, const railmodal::modal::SlicingOptions& slicing_options) {
  if (!uses_slicing(name, dofs)) return std::make_unique<railmodal::modal::DenseEigensolver>();
  return std::make_unique<railmodal::modal::SlicingEigensolver>(slicing_options);
}

}  // namespace

int main(int argc, char** argv) {
#ifdef RAILMODAL_WITH_MPI
  const railmodal::modal::mpi::Session mpi(argc, argv);
#endif
  railmodal::StageTool tool("eigs", "Base modes and reduced model of a moving-frame FE model.");

  // 1. Options: the FE model, which modes (a count or a frequency limit),
  //    the modal damping ratio of every mode, the output file.
  std::string fe_path, out_path = "beam.modes.h5";
  Eigen::Index modes = 0;
  double max_frequency = 0.0, modal_damping = 0.0;
  tool.app().add_option("--fe", fe_path, "FE artifact (railmodal.fe)")->required();
  namespace checks = railmodal::checks;
  auto* modes_option = tool.app()
                           .add_option("-m,--modes", modes, "number of lowest modes")
                           ->default_str("")
                           ->check(checks::positive_integer());
  auto* frequency_option =
      tool.app()
          .add_option("--max-frequency", max_frequency, "keep all modes up to this frequency (Hz)")
          ->default_str("")
          ->check(checks::positive());
  modes_option->excludes(frequency_option);
  tool.app()
      .add_option("--modal-damping", modal_damping,
                  "modal damping ratio zeta of every mode (the bed damps too)")
      ->check(checks::non_negative());
  tool.app().add_option("-o,--out", out_path, "modes artifact to write (railmodal.modes)");
  std::string solver_name = "auto";
  railmodal::modal::SlicingOptions slicing;
  using Lanczos = railmodal::modal::SlicingOptions::Lanczos;
  std::string lanczos_name = slicing.lanczos == Lanczos::arpack ? "arpack" : "block";
  tool.app()
      .add_option("--solver", solver_name, "eigensolver: dense, slicing, or auto (dense up to 3000 DOFs)")
      ->check(CLI::IsMember({"auto", "dense", "slicing"}));
  tool.app()
      .add_option("--slice-modes", slicing.modes_per_slice,
                  "target number of modes per slice (slicing solver)")
      ->check(checks::positive_integer());
  tool.app()
      .add_option("--lanczos", lanczos_name,
                  "Lanczos of the slicing solver: block (several solves per pass) or arpack (one per step)")
      ->check(CLI::IsMember({"arpack", "block"}));
  tool.app()
      .add_option("--block-size", slicing.block_size,
                  "right-hand sides per solve of the block Lanczos (slicing solver)")
      ->check(checks::positive_integer());
  std::string symmetry = "auto";
  tool.app()
      .add_option("--symmetry", symmetry,
                  "auto: solve the even and odd modes of a mirror-symmetric rail apart; none: the whole "
                  "model at once")
      ->check(CLI::IsMember({"auto", "none"}));
#ifdef RAILMODAL_WITH_MPI
  int ranks_per_slice = 1;
  std::string spread_checks = "auto";
  tool.not_recorded(
      tool.app()
          .add_option(
              "--spread-checks", spread_checks,
              "check and project the modes by blocks of rows over the ranks (eq. 2.7g): always; never "
              "(rank 0 alone, on its node's cores); auto: when the ranks span more than one node")
          ->check(CLI::IsMember({"auto", "always", "never"})));
  tool.not_recorded(
      tool.app()
          .add_option("--ranks-per-slice", ranks_per_slice,
                      "ranks factorising each slice's pencil together with the distributed MUMPS (a divisor "
                      "of the job's ranks; 1: each rank its own slices)")
          ->check(checks::positive_integer()));
#endif
  std::string base_name = "attached";
  tool.app()
      .add_option("--base", base_name,
                  "attached: modes of K + Kw (the bed or suspension in the base); free: modes of K alone, Kw "
                  "projected on them (eq. 2.8a)")
      ->check(CLI::IsMember({"attached", "free"}));

  const int status = tool.run(argc, argv, [&] {
    railmodal::modal::ModeSelection selection;
    if (modes_option->count()) selection.count = modes;
    if (frequency_option->count()) selection.max_frequency_hz = max_frequency;
    slicing.lanczos = lanczos_name == "arpack" ? Lanczos::arpack : Lanczos::block;
#ifdef RAILMODAL_WITH_MPI
    railmodal::modal::mpi::require_groups(ranks_per_slice, mpi);
#endif
    railmodal::io::check_destination(out_path, tool.overwrite());
    railmodal::io::require_schema(fe_path, railmodal::modal::kFeSchema, "--fe");

    // 2. Read the FE matrices.
    railmodal::log::Stopwatch clock;
    const railmodal::modal::FeModel fe = railmodal::modal::read_fe_model(fe_path);
    railmodal::log::info("read ", fe.dof_count(), " DOFs in ", clock.lap(), " s");

    // 3. Base modes of the symmetric pencil (K + Kw, M) (eq. 2.6), or (K, M) for a free base (eq. 2.8a).
    //    By symmetry class when the rail is mirror-symmetric (eq. 2.6i), the two classes in two processes
    //    when OpenBLAS may use two threads.
    const auto base =
        base_name == "free" ? railmodal::modal::ModalBase::free : railmodal::modal::ModalBase::attached;
    const railmodal::modal::SparseMatrix stiffness = railmodal::modal::base_stiffness(fe, base);
    const auto solver = make_solver(solver_name, fe.dof_count(), slicing);
    std::unique_ptr<railmodal::modal::SymmetricEigensolver> split;
#ifdef RAILMODAL_WITH_MPI
    // On MPI the slices and classes over the ranks (no fork); a dense solve on rank 0 alone.
    if (uses_slicing(solver_name, fe.dof_count())) {
      split = std::make_unique<railmodal::modal::mpi::MpiSlicingEigensolver>(
          slicing, symmetry == "auto" ? fe.mirror : std::nullopt, mpi, ranks_per_slice);
    } else if (!mpi.root()) {
      return;
    } else {
      mpi.use_node_cores();  // the other ranks are done
      if (symmetry == "auto" && fe.mirror) {
        split = std::make_unique<railmodal::modal::MirrorSplitEigensolver>(*solver, *fe.mirror, false);
      }
    }
#else
    if (symmetry == "auto" && fe.mirror) {
      split = std::make_unique<railmodal::modal::MirrorSplitEigensolver>(
          *solver, *fe.mirror, railmodal::modal::blas::threads() >= 2);
    }
#endif
    railmodal::modal::EigenPairs pairs = (split ? *split : *solver).lowest_modes(stiffness, fe.M, selection);
#ifdef RAILMODAL_WITH_MPI
    // Over the ranks, or on rank 0 alone: on one node it has the node's cores for the same flops without
    // sending the modes' rows (auto).
    const bool spread = uses_slicing(solver_name, fe.dof_count()) && mpi.size() > 1 &&
                        (spread_checks == "always" || (spread_checks == "auto" && mpi.nodes() > 1));
    if (!mpi.root() && !spread) return;  // rank 0 checks, projects and writes
    const bool root = mpi.root();        // the other ranks have no modes
#else
    const bool root = true;
#endif
    if (root) railmodal::log::info("solved for ", pairs.omega.size(), " modes in ", clock.lap(), " s");

    // 4. Check every mode independently of the solver (eq. 2.7), the zero-frequency ones by their
    //    rigid-body content (eqs. 2.7b–2.7d), separated first where the solver mixed rigid-body motions
    //    with other zero modes. Spread over the ranks, each sums over its block of rows (eq. 2.7g), and rank
    //    0 projects the same way in step 5 while the others serve it.
    const Eigen::MatrixXd rigid_fields = railmodal::modal::rigid_body_fields(fe);
    if (root && railmodal::modal::separate_rigid_modes(stiffness, fe.M, rigid_fields, pairs)) {
      railmodal::log::info("separated the zero-frequency modes into rigid-body motions and the rest");
    }
    railmodal::modal::ModeQuality quality;
    railmodal::modal::SparseProjection projection;  // none: on this process
#ifdef RAILMODAL_WITH_MPI
    std::optional<railmodal::modal::mpi::RowBlocks> blocks;
    if (spread) {
      mpi.share_node_cores();  // all ranks work again
      blocks.emplace(MPI_COMM_WORLD,
                     std::vector<const railmodal::modal::SparseMatrix*>{&stiffness, &fe.M, &fe.G, &fe.A,
                                                                        &fe.Cw, &fe.Kcw, &fe.Kw},
                     pairs);
      quality = blocks->quality(stiffness, fe.M, rigid_fields);
      if (!root) {
        blocks->serve();
        return;
      }
      projection = blocks->projection();
    }
#endif
    if (!projection) quality = railmodal::modal::mode_quality(stiffness, fe.M, pairs, rigid_fields);
    railmodal::modal::require_accurate(quality);
    if (quality.rigid_count > 0) {
      double lambda = 0.0, beta = 0.0, defect = 0.0;
      for (Eigen::Index r = 0; r < quality.rigid.size(); ++r) {
        if (!quality.rigid(r)) continue;
        lambda = std::max(lambda, pairs.omega(r) * pairs.omega(r));
        beta = std::max(beta, quality.zero_backward_error(r));
        defect = std::max(defect, 1.0 - quality.rigid_content(r));
      }
      railmodal::log::info(quality.rigid_count, " rigid-body modes (w^2 <= ", lambda, " rad^2/s^2, limit ",
                           quality.zero_eigenvalue_limit, "; |K phi| / (|K| |phi|) <= ", beta, ", limit ",
                           railmodal::modal::kZeroBackwardError, "; rigid content >= 1 - ", defect,
                           ", limit 1 - ", railmodal::modal::kRigidContentDefect, "; eq. 2.7d)");
    }
    railmodal::log::info("checked the residuals and M-orthonormality in ", clock.lap(), " s");

    // 5. Project the moving-frame and bed matrices on the modes (eq. 2.7); the modes of a mirror split give
    //    matrices with exact zeros between the classes (eq. 2.7e), which the solver steps block by block.
    const railmodal::modal::ReducedModel model = railmodal::modal::project(
        fe, pairs, Eigen::VectorXd::Constant(pairs.omega.size(), modal_damping), base, projection);
#ifdef RAILMODAL_WITH_MPI
    if (blocks) blocks->stop();
#endif
    railmodal::log::info("projected G, A, Cw, Kcw", base == railmodal::modal::ModalBase::free ? ", Kw" : "",
                         " in ", clock.lap(), " s");

    // 6. Write the artifact.
    auto out = tool.create_artifact(out_path, railmodal::modal::kModesSchema,
                                    railmodal::modal::kModesSchemaVersion, {fe_path});
    railmodal::modal::write_modes(pairs, quality, model, out);
    out.commit();
    railmodal::log::info("wrote the artifact in ", clock.lap(), " s");
    const double to_hz = 1.0 / (2.0 * std::numbers::pi);
    railmodal::log::info("wrote ", out_path, ": ", pairs.omega.size(), " modes, ", pairs.omega(0) * to_hz,
                         " to ", pairs.omega(pairs.omega.size() - 1) * to_hz, " Hz; max backward error ",
                         quality.max_backward_error, ", max relative residual ",
                         quality.max_relative_residual, ", M-orthonormality error ",
                         quality.orthonormality_error);
  });
#ifdef RAILMODAL_WITH_MPI
  if (status != railmodal::exit_ok && mpi.size() > 1) mpi.abort(status);
#endif
  return status;
}
