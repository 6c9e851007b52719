#include "plugins/execution/nmpc/ipopt_tnlp.h"

#include <algorithm>
#include <cmath>

#include "core/common/check.h"

namespace tracer::nmpc {

void CentroidalTnlp::Prepare(const PrimalDual* start, bool start_has_duals, PrimalDual* solution,
                             std::chrono::steady_clock::time_point deadline) {
  TRACER_CHECK(start != nullptr && solution != nullptr);
  TRACER_CHECK(static_cast<int>(start->x.size()) == nlp_.num_variables());
  TRACER_CHECK(static_cast<int>(start->lambda.size()) == nlp_.num_constraints());
  start_ = start;
  start_has_duals_ = start_has_duals;
  solution_ = solution;
  deadline_ = deadline;
  final_status_ = Ipopt::INTERNAL_ERROR;
  stopped_at_deadline_ = false;
}

bool CentroidalTnlp::get_nlp_info(Ipopt::Index& n, Ipopt::Index& m, Ipopt::Index& nnz_jac_g,
                                  Ipopt::Index& nnz_h_lag, IndexStyleEnum& index_style) {
  n = nlp_.num_variables();
  m = nlp_.num_constraints();
  nnz_jac_g = nlp_.jacobian_nonzeros();
  nnz_h_lag = nlp_.hessian_nonzeros();
  index_style = C_STYLE;
  return true;
}

bool CentroidalTnlp::get_bounds_info(Ipopt::Index, Ipopt::Number* x_l, Ipopt::Number* x_u, Ipopt::Index,
                                     Ipopt::Number* g_l, Ipopt::Number* g_u) {
  nlp_.Bounds(x_l, x_u, g_l, g_u);
  return true;
}

bool CentroidalTnlp::get_starting_point(Ipopt::Index n, bool init_x, Ipopt::Number* x, bool init_z,
                                        Ipopt::Number* z_L, Ipopt::Number* z_U, Ipopt::Index m,
                                        bool init_lambda, Ipopt::Number* lambda) {
  TRACER_CHECK(start_ != nullptr);
  if (init_x) std::copy_n(start_->x.begin(), n, x);
  if (init_z || init_lambda) {
    // Ipopt asks for duals only with warm_start_init_point = yes; refuse
    // (fail loudly) rather than hand it made-up multipliers.
    if (!start_has_duals_) return false;
    if (init_z) {
      std::copy_n(start_->z_L.begin(), n, z_L);
      std::copy_n(start_->z_U.begin(), n, z_U);
    }
    if (init_lambda) std::copy_n(start_->lambda.begin(), m, lambda);
  }
  return true;
}

bool CentroidalTnlp::get_constraints_linearity(Ipopt::Index, LinearityType* const_types) {
  for (int k = 0; k < nlp_.shape().num_stages; ++k) {
    for (int i = 0; i < kStateSize; ++i) const_types[CentroidalNlp::DynamicsRow(k) + i] = NON_LINEAR;
    for (int leg = 0; leg < kNumLegs; ++leg) const_types[CentroidalNlp::NormalForceRow(k, leg)] = LINEAR;
  }
  return true;
}

bool CentroidalTnlp::eval_f(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Number& obj_value) {
  obj_value = nlp_.Cost(x);
  return std::isfinite(obj_value);
}

bool CentroidalTnlp::eval_grad_f(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Number* grad_f) {
  nlp_.CostGradient(x, grad_f);
  return true;
}

bool CentroidalTnlp::eval_g(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Index, Ipopt::Number* g) {
  nlp_.Constraints(x, g);
  return true;
}

bool CentroidalTnlp::eval_jac_g(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Index, Ipopt::Index,
                                Ipopt::Index* iRow, Ipopt::Index* jCol, Ipopt::Number* values) {
  if (values == nullptr) {
    nlp_.JacobianStructure(iRow, jCol);
  } else {
    nlp_.Jacobian(x, values);
  }
  return true;
}

bool CentroidalTnlp::eval_h(Ipopt::Index, const Ipopt::Number*, bool, Ipopt::Number obj_factor, Ipopt::Index,
                            const Ipopt::Number*, bool, Ipopt::Index, Ipopt::Index* iRow, Ipopt::Index* jCol,
                            Ipopt::Number* values) {
  if (values == nullptr) {
    nlp_.HessianStructure(iRow, jCol);
  } else {
    nlp_.Hessian(obj_factor, values);
  }
  return true;
}

void CentroidalTnlp::finalize_solution(Ipopt::SolverReturn status, Ipopt::Index n, const Ipopt::Number* x,
                                       const Ipopt::Number* z_L, const Ipopt::Number* z_U, Ipopt::Index m,
                                       const Ipopt::Number* /*g*/, const Ipopt::Number* lambda,
                                       Ipopt::Number obj_value, const Ipopt::IpoptData*,
                                       Ipopt::IpoptCalculatedQuantities*) {
  TRACER_CHECK(solution_ != nullptr);
  final_status_ = status;
  final_cost_ = obj_value;
  solution_->x.assign(x, x + n);
  solution_->z_L.assign(z_L, z_L + n);
  solution_->z_U.assign(z_U, z_U + n);
  solution_->lambda.assign(lambda, lambda + m);
}

bool CentroidalTnlp::intermediate_callback(Ipopt::AlgorithmMode, Ipopt::Index, Ipopt::Number, Ipopt::Number,
                                           Ipopt::Number, Ipopt::Number, Ipopt::Number, Ipopt::Number,
                                           Ipopt::Number, Ipopt::Number, Ipopt::Index, const Ipopt::IpoptData*,
                                           Ipopt::IpoptCalculatedQuantities*) {
  if (std::chrono::steady_clock::now() > deadline_) {
    stopped_at_deadline_ = true;
    return false;  // Ipopt stops with User_Requested_Stop
  }
  return true;
}

}  // namespace tracer::nmpc
