//                 railmodal-static: static modal correction at one speed
//
// Sample runs:
//   railmodal-static --fe beam.fe.h5 --modes-file beam.modes.h5 --modes 50 --speed 83.333 -o beam.static.h5
//   railmodal-static --fe rail.fe.h5 --modes-file rail.modes.h5 --modes 200 --speed 83.333 -o rail.static.h5
//
// Description: the residual flexibility of formulation §5 (docs/formulation.md
// eq. 5.1) for the first m stored modes at speed V,
//     R = K_eq⁻¹ B − Φ K̃⁻¹ Φᵀ B,   K_eq = K + Kw − V² A + V Kcw,
// with B the unit loads at the contact DOFs (w of the beam's contact node; x,
// y, z of the 3D rail's): the quasi-static response of the discarded modes.
// K_eq (non-symmetric) is factorised once by UMFPACK. The identity "modal +
// correction = physical static solution at the loaded DOFs" (eq. 5.2) is
// checked and its relative error stored. The modes must have been computed
// from this FE artifact (its SHA-256 among their inputs). A speed above the
// model's lowest critical speed is refused unless --allow-supercritical. A model
// with zero-frequency rigid-body modes (the wheelset's spin, a free body; eq. 2.7d) gets the inertia-relief
// correction: both terms bordered by those fields (eq. 5.5). For receptances it adds the series
// R(s) ≈ R + s R₁ + s² R₂ at the contact DOFs (eq. 5.7): the discarded modes' own damping and inertia,
// from the residual fields (the stored shapes of the m modes, read whole).
// Writes railmodal.static (docs/artifacts.md).
//
// Built with RAILMODAL_WITH_MPI (build/bin/mpi/railmodal-static, the same options):
//   mpirun -np 4 build/bin/mpi/railmodal-static --fe rail.fe.h5 --modes-file rail.modes.h5 --modes 2000 ...
// K_eq's LU spread over the ranks by the distributed MUMPS (docs/formulation.md eq. 5.21), the critical-speed
// check on rank 1 while rank 0 reads, everything else (the reads, the modal part, the series, the write) on
// rank 0, whose solves the other ranks join. A failure on any rank ends the job (MPI_Abort).
#include <chrono>
#include <memory>
#include <string>

#include "common/error.hpp"
#include "common/log.hpp"
#include "common/option_checks.hpp"
#include "common/stage_tool.hpp"
#include "modal/critical_speed.hpp"
#include "modal/fe_model.hpp"
#include "modal/reduced_model.hpp"
#include "modal/static_correction.hpp"
#ifdef RAILMODAL_WITH_MPI
#include "modal/mpi_session.hpp"
#include "modal/sparse_lu.hpp"
#endif

namespace {

// The diagonal of a loaded-DOF matrix, "a, b, c": one entry per loaded DOF.
std::string diagonal(const Eigen::MatrixXd& m) {
  std::string text;
  for (Eigen::Index i = 0; i < m.rows(); ++i) text += railmodal::log::cat(i > 0 ? ", " : "", m(i, i));
  return text;
}

#ifdef RAILMODAL_WITH_MPI
// A job of several ranks checks the critical speeds on rank 1 while rank 0 reads the modes (paper rail: 27 s
// beside 44–52 s of reads) and sends rank 0 the result: the count below V (−1: undetermined) and the bracket.
constexpr int kCheckingRank = 1;
constexpr int kCriticalSpeedTag = 51;

void send_critical_speeds(const railmodal::modal::CriticalSpeedCheck& check) {
  const double values[3] = {check.below ? static_cast<double>(*check.below) : -1.0, check.lowest_low,
                            check.lowest_high};
  MPI_Send(values, 3, MPI_DOUBLE, 0, kCriticalSpeedTag, MPI_COMM_WORLD);
}

railmodal::modal::CriticalSpeedCheck received_critical_speeds(double speed) {
  double values[3] = {};
  MPI_Request request;
  MPI_Irecv(values, 3, MPI_DOUBLE, kCheckingRank, kCriticalSpeedTag, MPI_COMM_WORLD, &request);
  railmodal::modal::mpi::wait_without_polling(request, std::chrono::milliseconds(2));
  railmodal::modal::CriticalSpeedCheck check;
  check.speed = speed;
  if (values[0] >= 0.0) check.below = static_cast<Eigen::Index>(values[0]);
  check.lowest_low = values[1], check.lowest_high = values[2];
  return check;
}

// On the ranks but rank 0: their part of K_eq's LU and of each of its solves, as rank 0 announces them on
// `commands` (its matrix and right-hand sides are rank 0's), until it stops.
void follow_static_solves(const railmodal::modal::mpi::CommandChannel& commands, int rank) {
  using railmodal::modal::MumpsGroup;
  std::unique_ptr<railmodal::modal::SparseLU> lu;
  for (railmodal::modal::mpi::Command command;;) {
    commands.broadcast(command);
    if (command.kind != railmodal::modal::mpi::Command::Kind::call) return;  // stop (nothing is opened here)
    switch (command.call) {
      case MumpsGroup::Call::factorize:
        lu = std::make_unique<railmodal::modal::SparseLU>(Eigen::SparseMatrix<double>(),
                                                          commands.mumps_group(MPI_COMM_WORLD, rank, 0));
        break;
      case MumpsGroup::Call::solve:
      case MumpsGroup::Call::solve_transposed:
        lu->solve(nullptr, command.columns, command.call == MumpsGroup::Call::solve_transposed);
        break;
      case MumpsGroup::Call::release:
        lu.reset();
        break;
    }
  }
}
#endif

}  // namespace

int main(int argc, char** argv) {
#ifdef RAILMODAL_WITH_MPI
  const railmodal::modal::mpi::Session mpi(argc, argv);
  const railmodal::modal::mpi::CommandChannel commands(MPI_COMM_WORLD);
#endif
  railmodal::StageTool tool("static", "Static modal correction (residual flexibility) at one speed.");

  // 1. Options: the FE model and its modes, how many modes the time
  //    integration keeps, the running speed, the output file.
  std::string fe_path, modes_path, out_path = "beam.static.h5";
  Eigen::Index modes = 0;
  double speed = 0.0;
  tool.app().add_option("--fe", fe_path, "FE artifact (railmodal.fe)")->required();
  tool.app()
      .add_option("--modes-file", modes_path, "modes artifact of that FE model (railmodal.modes)")
      ->required();
  tool.app()
      .add_option("-m,--modes", modes, "number of modes kept (leading modes of --modes-file)")
      ->required()
      ->check(railmodal::checks::positive_integer());
  bool allow_supercritical = false;
  tool.app()
      .add_option("-V,--speed", speed, "vehicle speed V (m/s)")
      ->required()
      ->check(railmodal::checks::non_negative());
  tool.app().add_flag("--allow-supercritical", allow_supercritical,
                      "compute the correction (with a warning) above the model's lowest critical speed");
  tool.app().add_option("-o,--out", out_path, "static correction artifact to write (railmodal.static)");

  const int status = tool.run(argc, argv, [&] {
    std::optional<railmodal::modal::MumpsGroup> ranks;  // K_eq's LU on this process alone
#ifdef RAILMODAL_WITH_MPI
    if (!mpi.root()) {
      if (mpi.rank() == kCheckingRank)
        send_critical_speeds(
            railmodal::modal::check_critical_speed(railmodal::modal::read_fe_model(fe_path), speed));
      return follow_static_solves(commands, mpi.rank());
    }
    if (mpi.size() > 1) {
      ranks = commands.mumps_group(MPI_COMM_WORLD, 0, 0);
      railmodal::log::info("mpi: K_eq's LU over ", mpi.size(),
                           " ranks (distributed MUMPS), the rest on rank 0");
    }
    // The other ranks stop following once rank 0 is done (also when it fails: then MPI_Abort ends them).
    struct StopFollowers {
      const railmodal::modal::mpi::CommandChannel& commands;
      bool distributed;
      ~StopFollowers() {
        if (distributed) commands.broadcast({});
      }
    } const stop{commands, mpi.size() > 1};
#endif
    railmodal::io::check_destination(out_path, tool.overwrite());
    railmodal::io::require_schema(fe_path, railmodal::modal::kFeSchema, "--fe");
    railmodal::io::require_schema(modes_path, railmodal::modal::kModesSchema, "--modes-file");

    // 2. Read the physical matrices and the reduced model of the first m modes
    //    (computed from those very matrices).
    railmodal::modal::require_modes_of(modes_path, fe_path);
    railmodal::log::Stopwatch clock;
    const railmodal::modal::FeModel fe = railmodal::modal::read_fe_model(fe_path);
    const railmodal::modal::ReducedModel model = railmodal::modal::read_reduced_model(modes_path, modes);
    // The m modes' shapes at every DOF, for the residual fields of the series (eq. 5.8).
    const Eigen::MatrixXd shapes =
        railmodal::modal::open_modes_artifact(modes_path).read_columns("shapes", 0, modes);
    railmodal::log::info("read ", fe.dof_count(), " DOFs and ", modes, " mode shapes in ", clock.lap(), " s");

    // The speed against the critical speeds of the undamped model (the inertia of K + Kw − V²A, see
    // modal/critical_speed.hpp): above the lowest one the steady state the correction stands for is no
    // longer the quasi-static response of the discarded modes (K̃ indefinite, waves radiate), so it is
    // refused unless asked for.
#ifdef RAILMODAL_WITH_MPI
    const railmodal::modal::CriticalSpeedCheck critical =
        mpi.size() > 1 ? received_critical_speeds(speed) : railmodal::modal::check_critical_speed(fe, speed);
#else
    const railmodal::modal::CriticalSpeedCheck critical = railmodal::modal::check_critical_speed(fe, speed);
#endif
    if (critical.supercritical()) {
      const std::string above = railmodal::log::cat(
          "--speed ", speed, " m/s is above the lowest critical speed of the undamped model ", fe_path,
          ", between ", critical.lowest_low, " and ", critical.lowest_high, " m/s (", *critical.below,
          " critical speeds below V: K + Kw - V^2 A is indefinite)");
      if (!allow_supercritical)
        throw railmodal::InputError(above + "; give --allow-supercritical to compute the correction anyway");
      railmodal::log::warn(above, "; computing the correction as asked (--allow-supercritical)");
    } else if (!critical.below) {
      // The zero-frequency fields are bordered out, so a singular K + Kw − V²A means V is itself critical.
      const std::string at =
          railmodal::log::cat("--speed ", speed, " m/s is a critical speed of the undamped model ", fe_path,
                              " (K + Kw - V^2 A is singular)");
      if (!allow_supercritical)
        throw railmodal::InputError(at + "; give --allow-supercritical to compute the correction anyway");
      railmodal::log::warn(at, "; computing the correction as asked (--allow-supercritical)");
    }
    railmodal::log::info("checked the critical speeds in ", clock.lap(), " s");

    // 3. R = K_eq⁻¹B − Φ K̃⁻¹ ΦᵀB at the loaded and output DOFs (eq. 5.1), and its series in s (eq. 5.7).
    const railmodal::modal::StaticCorrection correction =
        railmodal::modal::static_correction(fe, model, speed, &shapes, std::move(ranks));
    railmodal::log::info("computed the correction and its series in ", clock.lap(), " s");

    // 4. Write the artifact.
    auto out = tool.create_artifact(out_path, railmodal::modal::kStaticSchema,
                                    railmodal::modal::kStaticSchemaVersion, {fe_path, modes_path});
    railmodal::modal::write_static_correction(correction, out);
    out.commit();
    railmodal::log::info(
        "wrote ", out_path, " in ", clock.lap(), " s: ", modes, " modes at ", speed,
        " m/s, diagonal of R_cc ", diagonal(correction.contact), " m/N of (K_eq^-1)_cc ",
        diagonal(correction.full_contact), " m/N; identity error ", correction.identity_error,
        ", static solve residual ", correction.static_solve_residual, "; diagonal of R_1 ",
        diagonal(correction.first_order), " m s/N, of R_2 ", diagonal(correction.second_order),
        " m s^2/N (identity error ", correction.series_identity_error, ")");
  });
#ifdef RAILMODAL_WITH_MPI
  if (status != railmodal::exit_ok && mpi.size() > 1) mpi.abort(status);
#endif
  return status;
}
