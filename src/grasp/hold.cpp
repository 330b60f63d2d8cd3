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
  for (std::size_t i = 0; i < rq.shares.size(); ++i) {
    const HoldPushShare& sh = rq.shares[i];
    const std::string where = "shares[" + std::to_string(i) + "]";
    if (sh.contact >= rq.contacts.size()) {
      bad(where + ".contact", "expected a contact index below " + std::to_string(rq.contacts.size()) + ", found " +
                                  std::to_string(sh.contact));
    }
    if (!std::isfinite(sh.share)) bad(where + ".share", "expected a finite share of F, found " + str(sh.share));
    if (!std::isfinite(sh.offset)) bad(where + ".offset", "expected a finite force (N), found " + str(sh.offset));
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
  rows = kHoldRows + static_cast<int>(rq.shares.size());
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
  // The shares' rows: push_i − share·F = offset.
  for (std::size_t s = 0; s < rq.shares.size(); ++s) {
    const HoldPushShare& sh = rq.shares[s];
    const std::size_t r = static_cast<std::size_t>(kHoldRows) + s;
    const double sign = rq.contacts[sh.contact].finger == 1 ? 1.0 : -1.0;
    for (std::size_t k = 0; k + 1 < ncols; ++k) {
      if (static_cast<std::size_t>(contact[k]) == sh.contact) A[r * ncols + k] = sign * rq.x_g.dot(force[k]);
    }
    A[r * ncols + ncols - 1] = -sh.share;
    b[r] = sh.offset;
  }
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

LpStatus hold_after_close(HoldSolver& solver, const HoldRequest& request, double tip_stiffness, CloseHoldResult& out) {
  detail::validate_hold_request(request);
  if (!request.shares.empty()) bad("shares", "expected none (hold_after_close sets them), found " + std::to_string(request.shares.size()));
  if (!(tip_stiffness > 0.0)) bad("tip_stiffness", "expected a stiffness > 0 (N/mm), found " + str(tip_stiffness));
  out = CloseHoldResult{};
  detail::reset_hold_result(request.contacts.size(), out.hold);
  out.hold.status = LpStatus::infeasible;
  // Per finger with two contacts: the near one (touching first) and the far one, δ behind.
  struct Pair {
    int finger = 0;
    std::size_t near = 0, far = 0;
    double gap = 0.0, onset = 0.0;  // δ (mm) and k δ (N): the far tip bears from F > k δ
  };
  std::vector<Pair> pairs;
  for (int finger = 1; finger <= 2; ++finger) {
    std::vector<std::size_t> on;
    for (std::size_t i = 0; i < request.contacts.size(); ++i) {
      if (request.contacts[i].finger == finger) on.push_back(i);
    }
    if (on.size() != 2) continue;
    // Along the finger's push direction: the contact with the smaller coordinate is nearer the
    // finger, so it touches first.
    const double sign = finger == 1 ? 1.0 : -1.0;
    const double a = sign * request.x_g.dot(request.contacts[on[0]].contact.p_O);
    const double b = sign * request.x_g.dot(request.contacts[on[1]].contact.p_O);
    Pair p;
    p.finger = finger;
    p.near = b < a ? on[1] : on[0];  // ties: the first is near
    p.far = b < a ? on[0] : on[1];
    p.gap = std::abs(a - b);
    // Rigid tips (k = +∞) reach a far tip only without a gap.
    p.onset = p.gap == 0.0 ? 0.0 : tip_stiffness * p.gap;
    out.gap_mm[static_cast<std::size_t>(finger - 1)] = p.gap;
    pairs.push_back(p);
  }
  // Each far tip off (F ≤ k δ) or bearing (F ≥ k δ): every combination, the least valid F.
  const std::size_t combos = std::size_t{1} << pairs.size();
  HoldRequest rq;
  HoldResult hr;
  double best = std::numeric_limits<double>::infinity();
  bool trouble = false;
  for (std::size_t mask = 0; mask < combos; ++mask) {
    rq = request;
    rq.contacts.clear();
    std::vector<std::size_t> index(request.contacts.size(), request.contacts.size());  // request → rq
    for (std::size_t i = 0; i < request.contacts.size(); ++i) {
      bool off = false;
      for (std::size_t q = 0; q < pairs.size(); ++q) off = off || ((mask >> q & 1U) == 0 && pairs[q].far == i);
      if (off) continue;
      index[i] = rq.contacts.size();
      rq.contacts.push_back(request.contacts[i]);
    }
    bool reachable = true;
    for (std::size_t q = 0; q < pairs.size(); ++q) {
      if ((mask >> q & 1U) == 0) continue;
      reachable = reachable && std::isfinite(pairs[q].onset);
      rq.shares.push_back({index[pairs[q].far], 0.5, -pairs[q].onset / 2.0});
    }
    if (!reachable) continue;
    const LpStatus st = solver.solve(rq, hr);
    if (st == LpStatus::numerical_trouble || st == LpStatus::unbounded) trouble = true;
    if (st != LpStatus::optimal) continue;
    // The regime must be the one its F makes (a relative tolerance of 1e-9 at the onset).
    bool valid = true;
    for (std::size_t q = 0; q < pairs.size(); ++q) {
      const double tol = 1e-9 * std::max(1.0, pairs[q].onset);
      valid = valid && ((mask >> q & 1U) != 0 ? hr.f_req >= pairs[q].onset - tol : hr.f_req <= pairs[q].onset + tol);
    }
    if (!valid || !(hr.f_req < best)) continue;
    best = hr.f_req;
    out.hold.status = LpStatus::optimal;
    out.hold.f_req = hr.f_req;
    out.hold.iterations = hr.iterations;
    for (std::size_t i = 0; i < request.contacts.size(); ++i) {
      const bool kept = index[i] < request.contacts.size();
      out.hold.forces[i] = kept ? hr.forces[index[i]] : Vec3::Zero();
      out.hold.torsion_moments[i] = kept ? hr.torsion_moments[index[i]] : 0.0;
    }
    for (std::size_t q = 0; q < pairs.size(); ++q) {
      out.far_tip_bears[static_cast<std::size_t>(pairs[q].finger - 1)] = (mask >> q & 1U) != 0;
    }
  }
  if (out.hold.status != LpStatus::optimal && trouble) out.hold.status = LpStatus::numerical_trouble;
  return out.hold.status;
}

std::unique_ptr<HoldSolver> make_hold_solver(LpBackend backend) {
  switch (backend) {
    case LpBackend::in_house: return std::make_unique<detail::InHouseHoldSolver>();
    case LpBackend::clp: return detail::make_clp_hold_solver();
  }
  return std::make_unique<detail::InHouseHoldSolver>();
}

}  // namespace fingerforge::grasp
