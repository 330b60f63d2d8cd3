// The hold check of SPEC §11.3 (docs/quality.md "Hold"): the LP's rows (hold_lp.hpp), the
// in-house solver on the project's dense simplex (dense_simplex.hpp), Q_hold.
#include "fingerforge/grasp/hold.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>

#include "dense_simplex.hpp"
#include "fingerforge/core/error.hpp"
#include "fingerforge/grasp/grasp_matrix.hpp"
#include "hold_lp.hpp"

namespace fingerforge::grasp {

namespace {

std::string str(double x) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", x);
  return buf;
}
std::string str(const Vec3& v) { return "[" + str(v.x()) + ", " + str(v.y()) + ", " + str(v.z()) + "]"; }

[[noreturn]] void bad(const std::string& field, const std::string& what) { throw InputError("hold: " + field + ": " + what); }

}  // namespace

ExternalWrench weight_and_load(double mass_g, double gravity, double load_n, const Vec3& load_point_O) {
  if (!std::isfinite(mass_g) || mass_g < 0.0) bad("mass", "expected a mass >= 0 (g), found " + str(mass_g));
  if (!std::isfinite(gravity) || gravity < 0.0) bad("gravity", "expected an acceleration >= 0 (m/s²), found " + str(gravity));
  if (!std::isfinite(load_n) || load_n < 0.0) bad("load", "expected a force >= 0 (N), found " + str(load_n));
  if (!load_point_O.allFinite()) bad("load_point", "expected finite coordinates (mm), found " + str(load_point_O));
  ExternalWrench w;
  const Vec3 load(0.0, 0.0, -load_n);
  w.force = Vec3(0.0, 0.0, -(mass_g / 1000.0) * gravity) + load;  // the weight acts at the COM: no torque
  w.torque = load_point_O.cross(load);
  return w;
}

double q_hold(double f_req, double grip_force) {
  if (!(grip_force > 0.0) || !std::isfinite(f_req)) return 0.0;
  return std::clamp(1.0 - f_req / grip_force, 0.0, 1.0);
}

namespace detail {

void validate_hold_request(const HoldRequest& rq) {
  if (rq.contacts.empty()) bad("contacts", "expected at least one contact, found none");
  for (std::size_t i = 0; i < rq.contacts.size(); ++i) {
    const HoldContact& c = rq.contacts[i];
    const std::string where = "contacts[" + std::to_string(i) + "]";
    if (!c.contact.p_O.allFinite()) bad(where + ".p", "expected finite coordinates (mm), found " + str(c.contact.p_O));
    if (!c.contact.n_O.allFinite()) bad(where + ".n", "expected finite coordinates, found " + str(c.contact.n_O));
    if (!(c.contact.n_O.norm() > 0.0)) bad(where + ".n", "zero-length normal (expected a non-zero vector)");
    if (c.finger != 1 && c.finger != 2) bad(where + ".finger", "expected 1 or 2, found " + std::to_string(c.finger));
    if (!std::isfinite(c.torsion) || c.torsion < 0.0) {
      bad(where + ".torsion", "expected a torsional friction length >= 0 (mm), found " + str(c.torsion));
    }
  }
  if (!rq.x_g.allFinite() || !(std::abs(rq.x_g.norm() - 1.0) <= 1e-9)) {
    bad("x_g", "expected a unit vector, found " + str(rq.x_g));
  }
  if (!std::isfinite(rq.mu) || !(rq.mu > 0.0)) bad("mu", "expected a friction coefficient > 0, found " + str(rq.mu));
  if (rq.cone_edges < 3 || rq.cone_edges > kMaxHoldConeEdges) {
    bad("cone_edges", "expected an integer from 3 to " + std::to_string(kMaxHoldConeEdges) + ", found " +
                          std::to_string(rq.cone_edges));
  }
  if (!rq.external.force.allFinite()) bad("external.force", "expected finite components (N), found " + str(rq.external.force));
  if (!rq.external.torque.allFinite()) {
    bad("external.torque", "expected finite components (N·mm), found " + str(rq.external.torque));
  }
}

bool both_fingers_touch(const HoldRequest& rq) {
  bool one = false;
  bool two = false;
  for (const HoldContact& c : rq.contacts) (c.finger == 1 ? one : two) = true;
  return one && two;
}

void HoldLp::build(const HoldRequest& rq) {
  const int m = rq.cone_edges;
  cols = 1;
  torque_scale = 0.0;
  for (const HoldContact& c : rq.contacts) {
    cols += generators_per_contact(m, c.torsion);
    torque_scale = std::max(torque_scale, c.contact.p_O.norm());
  }
  if (!(torque_scale > 0.0)) torque_scale = 1.0;
  const double inv_l = 1.0 / torque_scale;
  const auto ncols = static_cast<std::size_t>(cols);
  A.resize(static_cast<std::size_t>(rows) * ncols);
  std::fill(A.begin(), A.end(), 0.0);
  b.resize(static_cast<std::size_t>(rows));
  c.resize(ncols);
  std::fill(c.begin(), c.end(), 0.0);
  c[ncols - 1] = 1.0;
  contact.resize(ncols - 1);
  force.resize(ncols - 1);
  moment.resize(ncols - 1);

  auto put = [&](std::size_t col, int i, const HoldContact& hc, const Mat3& R, double ft, double fo, double tau) {
    const Vec3 g = R.col(0) + ft * R.col(1) + fo * R.col(2);
    const Vec3 t = hc.contact.p_O.cross(g) + tau * R.col(0);
    contact[col] = i;
    force[col] = g;
    moment[col] = tau;
    for (int r = 0; r < 3; ++r) {
      A[static_cast<std::size_t>(r) * ncols + col] = g(r);
      A[static_cast<std::size_t>(3 + r) * ncols + col] = t(r) * inv_l;
    }
    const double push = rq.x_g.dot(g);
    if (hc.finger == 1) {
      A[6 * ncols + col] = push;
    } else {
      A[7 * ncols + col] = -push;
    }
  };
  std::size_t col = 0;
  if (static_cast<int>(cos_.size()) != m) {  // the edge directions, once per m
    cos_.resize(static_cast<std::size_t>(m));
    sin_.resize(static_cast<std::size_t>(m));
    const double step = 2.0 * std::numbers::pi / m;
    for (int j = 0; j < m; ++j) {
      cos_[static_cast<std::size_t>(j)] = std::cos(step * j);
      sin_[static_cast<std::size_t>(j)] = std::sin(step * j);
    }
  }
  for (std::size_t i = 0; i < rq.contacts.size(); ++i) {
    const HoldContact& hc = rq.contacts[i];
    const Mat3 R = contact_frame(hc.contact.n_O);
    const int ci = static_cast<int>(i);
    // SPEC §8's edges: ψ = 0.
    for (std::size_t j = 0; j < cos_.size(); ++j) put(col++, ci, hc, R, rq.mu * cos_[j], rq.mu * sin_[j], 0.0);
    if (hc.torsion > 0.0) {
      // The rings ψ = ±π/4: (µ cos φ cos ψ, µ sin φ cos ψ, torsion sin ψ), and the poles.
      const double h = std::numbers::sqrt2 / 2.0;
      for (double sign : {1.0, -1.0}) {
        for (std::size_t j = 0; j < cos_.size(); ++j) {
          put(col++, ci, hc, R, rq.mu * h * cos_[j], rq.mu * h * sin_[j], sign * hc.torsion * h);
        }
      }
      put(col++, ci, hc, R, 0.0, 0.0, hc.torsion);
      put(col++, ci, hc, R, 0.0, 0.0, -hc.torsion);
    }
  }
  FF_ASSERT(col + 1 == ncols, "every generator has its column");
  A[6 * ncols + ncols - 1] = -1.0;
  A[7 * ncols + ncols - 1] = -1.0;
  for (int r = 0; r < 3; ++r) {
    b[static_cast<std::size_t>(r)] = -rq.external.force(r);
    b[static_cast<std::size_t>(3 + r)] = -rq.external.torque(r) * inv_l;
  }
  b[6] = 0.0;
  b[7] = 0.0;
}

void HoldLp::extract(std::span<const double> x, std::size_t contacts, HoldResult& result) const {
  for (std::size_t i = 0; i < contacts; ++i) {
    result.forces[i].setZero();
    result.torsion_moments[i] = 0.0;
  }
  for (std::size_t k = 0; k + 1 < static_cast<std::size_t>(cols); ++k) {
    if (x[k] == 0.0) continue;
    const auto i = static_cast<std::size_t>(contact[k]);
    result.forces[i] += x[k] * force[k];
    result.torsion_moments[i] += x[k] * moment[k];
  }
  result.f_req = x[static_cast<std::size_t>(cols) - 1];
}

void reset_hold_result(std::size_t contacts, HoldResult& result) {
  result.status = LpStatus::numerical_trouble;
  result.f_req = std::numeric_limits<double>::infinity();
  result.forces.resize(contacts);
  result.torsion_moments.resize(contacts);
  for (std::size_t i = 0; i < contacts; ++i) {
    result.forces[i].setZero();
    result.torsion_moments[i] = 0.0;
  }
  result.iterations = 0;
}

bool begin_hold_solve(const HoldRequest& request, HoldLp& lp, HoldResult& result) {
  validate_hold_request(request);
  reset_hold_result(request.contacts.size(), result);
  if (!both_fingers_touch(request)) {
    result.status = LpStatus::infeasible;
    return false;
  }
  lp.build(request);
  return true;
}

namespace {

class InHouseHoldSolver final : public HoldSolver {
 public:
  [[nodiscard]] LpStatus solve(const HoldRequest& request, HoldResult& result) override {
    if (!begin_hold_solve(request, lp_, result)) return result.status;
    const LpStatus status = simplex_.solve(lp_.rows, lp_.cols, lp_.A, lp_.b, lp_.c);
    result.iterations = simplex_.iterations();
    result.status = status;
    if (status == LpStatus::optimal) lp_.extract(simplex_.x(), request.contacts.size(), result);
    return result.status;
  }
  [[nodiscard]] LpBackend backend() const override { return LpBackend::in_house; }

 private:
  HoldLp lp_;
  DenseSimplex simplex_;
};

}  // namespace

}  // namespace detail

std::unique_ptr<HoldSolver> make_hold_solver(LpBackend backend) {
  switch (backend) {
    case LpBackend::in_house: return std::make_unique<detail::InHouseHoldSolver>();
    case LpBackend::clp: return detail::make_clp_hold_solver();
  }
  return std::make_unique<detail::InHouseHoldSolver>();
}

}  // namespace fingerforge::grasp
