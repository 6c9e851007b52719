#pragma once
// Ipopt adapter of CentroidalNlp. It only delegates: every number it hands
// to Ipopt comes from the NLP or from the starting iterate it was given, and
// the final iterate is copied out unchanged. Internal to the nmpc plugin.

#include <chrono>
#include <vector>

#include <coin/IpTNLP.hpp>

#include "plugins/execution/nmpc/centroidal_nlp.h"

namespace tracer::nmpc {

/// A primal-dual iterate in the NLP's own ordering.
struct PrimalDual {
  std::vector<double> x;       ///< variables
  std::vector<double> z_L;     ///< lower-bound multipliers
  std::vector<double> z_U;     ///< upper-bound multipliers
  std::vector<double> lambda;  ///< constraint multipliers
  void Resize(int n, int m) {
    x.assign(n, 0.0);
    z_L.assign(n, 0.0);
    z_U.assign(n, 0.0);
    lambda.assign(m, 0.0);
  }
};

class CentroidalTnlp final : public Ipopt::TNLP {
 public:
  /// One adapter serves every solve of `nlp` (Ipopt's ReOptimizeTNLP needs
  /// the same object); `nlp` must outlive it.
  explicit CentroidalTnlp(const CentroidalNlp& nlp) : nlp_(nlp) {}

  /// Sets up the next solve: `start` seeds it (its duals used only when
  /// `start_has_duals`), the final iterate goes to `*solution`; both must
  /// outlive the solve. `deadline` stops the iterations (wall clock),
  /// because Ipopt 3.11 has no wall-time limit and its CPU-time limit
  /// accumulates across re-solves.
  void Prepare(const PrimalDual* start, bool start_has_duals, PrimalDual* solution,
               std::chrono::steady_clock::time_point deadline);

  /// Ipopt's final status, valid after finalize_solution.
  Ipopt::SolverReturn final_status() const { return final_status_; }
  double final_cost() const { return final_cost_; }
  bool stopped_at_deadline() const { return stopped_at_deadline_; }

  bool get_nlp_info(Ipopt::Index& n, Ipopt::Index& m, Ipopt::Index& nnz_jac_g, Ipopt::Index& nnz_h_lag,
                    IndexStyleEnum& index_style) override;
  bool get_bounds_info(Ipopt::Index n, Ipopt::Number* x_l, Ipopt::Number* x_u, Ipopt::Index m,
                       Ipopt::Number* g_l, Ipopt::Number* g_u) override;
  bool get_starting_point(Ipopt::Index n, bool init_x, Ipopt::Number* x, bool init_z, Ipopt::Number* z_L,
                          Ipopt::Number* z_U, Ipopt::Index m, bool init_lambda, Ipopt::Number* lambda) override;
  bool get_constraints_linearity(Ipopt::Index m, LinearityType* const_types) override;
  bool eval_f(Ipopt::Index n, const Ipopt::Number* x, bool new_x, Ipopt::Number& obj_value) override;
  bool eval_grad_f(Ipopt::Index n, const Ipopt::Number* x, bool new_x, Ipopt::Number* grad_f) override;
  bool eval_g(Ipopt::Index n, const Ipopt::Number* x, bool new_x, Ipopt::Index m, Ipopt::Number* g) override;
  bool eval_jac_g(Ipopt::Index n, const Ipopt::Number* x, bool new_x, Ipopt::Index m, Ipopt::Index nele_jac,
                  Ipopt::Index* iRow, Ipopt::Index* jCol, Ipopt::Number* values) override;
  bool eval_h(Ipopt::Index n, const Ipopt::Number* x, bool new_x, Ipopt::Number obj_factor, Ipopt::Index m,
              const Ipopt::Number* lambda, bool new_lambda, Ipopt::Index nele_hess, Ipopt::Index* iRow,
              Ipopt::Index* jCol, Ipopt::Number* values) override;
  void finalize_solution(Ipopt::SolverReturn status, Ipopt::Index n, const Ipopt::Number* x,
                         const Ipopt::Number* z_L, const Ipopt::Number* z_U, Ipopt::Index m,
                         const Ipopt::Number* g, const Ipopt::Number* lambda, Ipopt::Number obj_value,
                         const Ipopt::IpoptData* ip_data, Ipopt::IpoptCalculatedQuantities* ip_cq) override;
  bool intermediate_callback(Ipopt::AlgorithmMode mode, Ipopt::Index iter, Ipopt::Number obj_value,
                             Ipopt::Number inf_pr, Ipopt::Number inf_du, Ipopt::Number mu, Ipopt::Number d_norm,
                             Ipopt::Number regularization_size, Ipopt::Number alpha_du, Ipopt::Number alpha_pr,
                             Ipopt::Index ls_trials, const Ipopt::IpoptData* ip_data,
                             Ipopt::IpoptCalculatedQuantities* ip_cq) override;

 private:
  const CentroidalNlp& nlp_;
  const PrimalDual* start_ = nullptr;
  bool start_has_duals_ = false;
  PrimalDual* solution_ = nullptr;
  std::chrono::steady_clock::time_point deadline_;
  Ipopt::SolverReturn final_status_ = Ipopt::INTERNAL_ERROR;
  double final_cost_ = 0.0;
  bool stopped_at_deadline_ = false;
};

}  // namespace tracer::nmpc
