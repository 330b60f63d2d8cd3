// The checks, their names and order, and the report's figure file names (core/outcome.hpp).
#include "fingerforge/core/outcome.hpp"

namespace fingerforge {

const char* check_name(Check c) {
  switch (c) {
    case Check::feasible: return "feasible";
    case Check::no_contact: return "no_contact";
    case Check::contact_feasibility: return "contact_feasibility";
    case Check::base_collision: return "base_collision";
    case Check::stroke: return "stroke";
    case Check::force_closure: return "force_closure";
    case Check::finger_collision: return "finger_collision";
    case Check::hold: return "hold";
  }
  return "?";
}

const char* check_label(Check c) {
  switch (c) {
    case Check::feasible: return "feasible";
    case Check::no_contact: return "no contact";
    case Check::contact_feasibility: return "contact feasibility";
    case Check::base_collision: return "finger-base collision";
    case Check::stroke: return "gripper stroke";
    case Check::force_closure: return "no force closure";
    case Check::finger_collision: return "finger collision";
    case Check::hold: return "cannot hold (F_req > grip force)";
  }
  return "?";
}

std::vector<Check> method_checks(Method m) {
  if (m == Method::paper) {
    return {Check::no_contact, Check::contact_feasibility, Check::base_collision, Check::stroke, Check::force_closure};
  }
  return {Check::no_contact,    Check::contact_feasibility, Check::finger_collision,
          Check::stroke,        Check::force_closure,       Check::hold};
}

std::size_t decisive_check(std::span<const Check> order, const RejectionCounts& rejected) {
  std::size_t last = 0;
  for (std::size_t i = 0; i < order.size(); ++i) {
    if (at(rejected, order[i]) > 0) last = i;
  }
  return last;
}

bool is_report_figure_file(const std::string& n) {
  if (n == "figures.pdf") return true;
  const std::size_t dot = n.rfind('.');
  if (dot == std::string::npos) return false;
  const std::string ext = n.substr(dot);
  if (ext != ".svg" && ext != ".png") return false;
  for (const char* prefix : {"grasp_", "map_", "chosen_", "fs_vs_df.", "measures.", "sensitivity.", "validation_"}) {
    if (n.rfind(prefix, 0) == 0) return true;
  }
  return false;
}

}  // namespace fingerforge
