#include "common/error.hpp"
#include "solver/integrators.hpp"

namespace railmodal::solver {

double discrepancy(const VectorXd& u, const VectorXd& u_ref) {  // (4.26)
  if (u.size() != u_ref.size())
    throw InputError("discrepancy: the series have " + std::to_string(u.size()) + " and " +
                     std::to_string(u_ref.size()) + " samples");
  const double reference = u_ref.norm();
  if (!(reference > 0.0)) throw InputError("discrepancy: the reference series is zero");
  return (u - u_ref).norm() / reference;
}

}  // namespace railmodal::solver
