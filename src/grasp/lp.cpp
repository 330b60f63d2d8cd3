#include "fingerforge/grasp/lp.hpp"

#include "lp_backends.hpp"

namespace fingerforge::grasp {

std::string_view to_string(LpStatus status) {
  switch (status) {
    case LpStatus::optimal: return "optimal";
    case LpStatus::infeasible: return "infeasible";
    case LpStatus::unbounded: return "unbounded";
    case LpStatus::numerical_trouble: return "numerical_trouble";
  }
  return "numerical_trouble";
}

std::string_view to_string(LpBackend backend) {
  switch (backend) {
    case LpBackend::in_house: return "in-house";
    case LpBackend::clp: return "clp";
  }
  return "in-house";
}

std::optional<LpBackend> parse_lp_backend(std::string_view name) {
  if (name == "in-house") return LpBackend::in_house;
  if (name == "clp") return LpBackend::clp;
  return std::nullopt;
}

std::unique_ptr<LpSolver> make_lp_solver(LpBackend backend) {
  switch (backend) {
    case LpBackend::in_house: return detail::make_in_house_solver();
    case LpBackend::clp: return make_clp_solver();
  }
  return detail::make_in_house_solver();
}

}  // namespace fingerforge::grasp
