// Numerical robustness of the search (issue 7 item 5, docs/reliability.md "Numerical
// robustness"): near-degenerate parts and contacts give finite answers that agree with
// hand-derived or slow-reference ones; tiny, huge and far-away parts give the answers their
// geometry implies; turning a part about z by whole θ steps shifts its pose grid.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <map>
#include <optional>
#include <random>
#include <string>

#include "fingerforge/contact/ray_mesh.hpp"
#include "fingerforge/design/search.hpp"
#include "support/support.hpp"
#include "design/design_fixtures.hpp"

namespace fingerforge {
namespace {

constexpr double kSlack = 1e-9;  // SPEC §4's slack, and the width of the boundary band below

// ---------------------------------------------------------------------------------------
// Parts

double cross2(const Vec2& a, const Vec2& b, const Vec2& c) {
  return (b - a).x() * (c - a).y() - (b - a).y() * (c - a).x();
}

// A simple counter-clockwise polygon extruded from z0 to z1; the caps are ear-clipped, so the
// polygon need not be star-shaped (test::extrude_polygon fans from the centroid, which a
// polygon with spikes off its axis does not allow). `rings`: heights between z0 and z1 where
// the walls get a ring of vertices (and horizontal edges).
TriangleMesh extrude_simple(const std::vector<Vec2>& poly, double z0, double z1,
                            const std::vector<double>& rings = {}) {
  TriangleMesh m;
  const auto n = static_cast<std::uint32_t>(poly.size());
  std::vector<double> layers = {z0};
  layers.insert(layers.end(), rings.begin(), rings.end());
  layers.push_back(z1);
  for (double z : layers) {
    for (const Vec2& p : poly) m.vertices.emplace_back(p.x(), p.y(), z);
  }
  const auto top = static_cast<std::uint32_t>(n * (layers.size() - 1));
  std::vector<std::uint32_t> idx(n);
  for (std::uint32_t i = 0; i < n; ++i) idx[i] = i;
  std::vector<Triangle> cap;
  while (idx.size() > 3) {
    bool clipped = false;
    const std::size_t k = idx.size();
    for (std::size_t i = 0; i < k && !clipped; ++i) {
      const std::uint32_t a = idx[(i + k - 1) % k], b = idx[i], c = idx[(i + 1) % k];
      if (!(cross2(poly[a], poly[b], poly[c]) > 0)) continue;
      bool empty = true;
      for (std::uint32_t v : idx) {
        if (v == a || v == b || v == c) continue;
        if (cross2(poly[a], poly[b], poly[v]) >= 0 && cross2(poly[b], poly[c], poly[v]) >= 0 &&
            cross2(poly[c], poly[a], poly[v]) >= 0) {
          empty = false;
          break;
        }
      }
      if (!empty) continue;
      cap.push_back({a, b, c});
      idx.erase(idx.begin() + static_cast<long>(i));
      clipped = true;
    }
    if (!clipped) throw std::runtime_error("extrude_simple: the polygon is not simple and counter-clockwise");
  }
  cap.push_back({idx[0], idx[1], idx[2]});
  for (const Triangle& t : cap) {
    m.triangles.push_back({t[0], t[2], t[1]});                    // bottom, facing −z
    m.triangles.push_back({top + t[0], top + t[1], top + t[2]});  // top, facing +z
  }
  for (std::uint32_t k = 0; k + 1 < layers.size(); ++k) {
    const std::uint32_t b = k * n, u = (k + 1) * n;
    for (std::uint32_t i = 0; i < n; ++i) {
      const std::uint32_t j = (i + 1) % n;
      m.triangles.push_back({b + i, b + j, u + j});
      m.triangles.push_back({b + i, u + j, u + i});
    }
  }
  return m;
}

// A random star-shaped polygon (random radius at each of n jittered, increasing angles):
// concave wherever the radii dip; convex when `convex` (points of an ellipse).
std::vector<Vec2> random_polygon(std::mt19937_64& rng, bool convex) {
  std::uniform_int_distribution<int> un(convex ? 5 : 7, convex ? 40 : 48);
  const int n = un(rng);
  std::uniform_real_distribution<double> u01(0, 1);
  std::vector<Vec2> p;
  const double a = 22 + 20 * u01(rng), b = 16 + 20 * u01(rng);
  const double r_lo = 12 + 8 * u01(rng), r_hi = r_lo + 6 + 22 * u01(rng);
  const double phase = 2 * M_PI * u01(rng);
  for (int i = 0; i < n; ++i) {
    const double t = phase + 2 * M_PI * (i + 0.8 * (u01(rng) - 0.5)) / n;
    if (convex) {
      p.emplace_back(a * std::cos(t), b * std::sin(t));
    } else {
      const double r = r_lo + (r_hi - r_lo) * u01(rng);
      p.emplace_back(r * std::cos(t), r * std::sin(t));
    }
  }
  return p;
}

TriangleMesh translated(TriangleMesh m, const Vec3& t) {
  for (Vec3& v : m.vertices) v += t;
  return m;
}

TriangleMesh scaled(TriangleMesh m, double s) {
  for (Vec3& v : m.vertices) v *= s;
  return m;
}

TriangleMesh turned_about_z(TriangleMesh m, double phi) {
  const Mat3 r = Eigen::AngleAxisd(phi, Vec3::UnitZ()).toRotationMatrix();
  for (Vec3& v : m.vertices) v = r * v;
  return m;
}

PreparedPart prepared(const std::string& name, const TriangleMesh& mesh, const Job& job,
                      std::optional<Vec3> com = std::nullopt, const Vec3& rotate_deg = Vec3::Zero()) {
  LoadOptions load;
  load.com_file = com;
  load.rotate_deg = rotate_deg;
  return test::prepared_mesh(name, mesh, job, 100, 0.6, load);
}

// Every pose of every design: out[design][pose], pose θ-major as in SearchResult, by the
// search's own per-θ kernel (run_search without the summary's ε, which costs 1.4 ms a grasp).
std::vector<std::vector<PoseOutcome>> all_outcomes(const PreparedPart& p, const Job& job, const PoseGrid& grid) {
  const std::size_t ny = grid.y_o.size();
  std::vector<std::vector<PoseOutcome>> out(job.finger.d_f.size(), std::vector<PoseOutcome>(grid.size()));
  SearchWorkspace ws;
  std::vector<std::vector<PoseOutcome>> slab;
  for (std::size_t ti = 0; ti < grid.theta.size(); ++ti) {
    evaluate_theta(p, job, grid, ti, ws, slab);
    for (std::size_t di = 0; di < out.size(); ++di) {
      std::copy(slab[di].begin(), slab[di].end(), out[di].begin() + static_cast<long>(ti * ny));
    }
  }
  return out;
}

// Everything an outcome reports is finite and the measures lie in [0, 1].
void expect_finite(const PoseOutcome& o, const std::string& where) {
  if (o.check == Check::no_contact) return;
  for (double s : o.s) ASSERT_TRUE(std::isfinite(s)) << where;
  if (o.check == Check::contact_feasibility) return;
  ASSERT_TRUE(std::isfinite(o.h)) << where;
  if (!o.feasible()) return;
  for (double q : {o.m.q_fc, o.m.q_com, o.m.q_r, o.m.q_v, o.m.q_net}) {
    ASSERT_TRUE(std::isfinite(q) && q >= 0 && q <= 1) << where << " measure " << q;
  }
  ASSERT_TRUE(std::isfinite(o.m.v) && o.m.v > 0) << where;
}

// ---------------------------------------------------------------------------------------
// Distance of a pose to the boundaries of SPEC §4's checks

// How far a pose is from every boundary its verdict depends on, each in the check's own
// units: a tip line from a section corner (mm; where a line starts or stops meeting the part,
// and where the hit face, so the contact normal, changes), |s_2 − s_3| from τ + 1e-9 (mm),
// h from h_t + 1e-9 (mm), d* from 1e-9 (N) and σ_6/σ_1 from 1e-9 (the rank). Only the checks
// the pose reached count. A pose within 1e-9 of one of them may rightly go either way when
// the geometry moves by rounding.
struct Margins {
  double corner = INFINITY, tolerance = INFINITY, base = INFINITY, closure = INFINITY, rank = INFINITY;
  // The boundary the pose is within `band` (mm) of, or within 1e-9 of d* or σ_6/σ_1's, else
  // nullptr.
  [[nodiscard]] const char* nearest(double band = kSlack) const {
    if (corner < band) return "corner";
    if (tolerance < band) return "contact_feasibility";
    if (base < band) return "base_collision";
    if (closure < kSlack) return "force_closure d*";
    if (rank < kSlack) return "rank";
    return nullptr;
  }
};

// The section's corners: the points where segments with different normals meet (the hit
// face, so the contact normal, changes there), or where one segment ends alone. Points where a
// wall's two triangles meet (their diagonal crosses the plane) have one normal and are left
// out: s and n are continuous across them. Section points are bitwise shared by neighbouring
// faces, so exact keys find them.
std::vector<Vec2> section_corners(const PreparedPart& p) {
  std::map<std::pair<double, double>, std::vector<Vec3>> normals;
  for (const SectionSegment& g : p.section.segments) {
    for (const Vec2& v : {g.a, g.b}) normals[{v.x(), v.y()}].push_back(g.n_out_O);
  }
  std::vector<Vec2> corners;
  for (const auto& [v, ns] : normals) {
    bool corner = ns.size() < 2;
    for (const Vec3& n : ns) corner = corner || (n - ns.front()).norm() > 1e-9;
    if (corner) corners.emplace_back(v.first, v.second);
  }
  return corners;
}

// The lateral offsets of the corners at θ, sorted.
std::vector<double> corner_laterals(const std::vector<Vec2>& corners, double theta) {
  const double c = std::cos(theta), sn = std::sin(theta);
  std::vector<double> l;
  for (const Vec2& v : corners) l.push_back(-v.x() * sn + v.y() * c);
  std::sort(l.begin(), l.end());
  return l;
}

double distance_to_sorted(const std::vector<double>& v, double x) {
  auto it = std::lower_bound(v.begin(), v.end(), x);
  double d = INFINITY;
  if (it != v.end()) d = std::min(d, *it - x);
  if (it != v.begin()) d = std::min(d, x - *std::prev(it));
  return d;
}

Margins margins_of(const PreparedPart& p, const Job& job, const std::vector<double>& laterals, double theta,
                   double y, double d_f, const PoseOutcome& o, grasp::QualityWorkspace& qws) {
  Margins m;
  for (double l : {y, y + d_f / 2, y - d_f / 2}) m.corner = std::min(m.corner, distance_to_sorted(laterals, l));
  if (o.check == Check::no_contact) return m;
  m.tolerance = std::abs(std::abs(o.s[1] - o.s[2]) - (job.finger.contact_tolerance + kSlack));
  if (o.check == Check::contact_feasibility) return m;
  m.base = std::abs(o.h - (job.finger.tip_depth.front() + kSlack));
  if (o.check == Check::base_collision) return m;
  grasp::QualityRequest req;
  const std::vector<Contact> c = pose_contacts(p, GraspPose{theta, y}, with_three_contacts(FingerShape{}, d_f), o);
  std::copy(c.begin(), c.end(), req.contacts.begin());
  grasp::QualityResult qr;
  (void)grasp::evaluate(*p.model, qws, req, qr);
  m.closure = std::abs(qr.lp.d - grasp::kForceClosureTolerance);
  m.rank = std::abs(qr.svd.sigma(5) / qr.svd.sigma(0) - grasp::kRankTolerance);
  return m;
}

// ---------------------------------------------------------------------------------------
// Comparing the outcomes of two parts that are the same up to a known map

struct Compare {
  double length_scale = 1.0;     // lengths of B = length_scale × those of A
  double length_tol = 1e-9;      // mm of A, on s and h
  double measure_tol = 1e-9;     // on Q_fc, Q_com, Q_net (and Q_v, v when compared)
  bool grazing = false;          // s_i to length_tol / |n_i·x_g|: a wall moved by δ moves the hit by δ/|n·x_g|
  double band = kSlack;          // poses this close to a boundary are excluded (in each check's units)
  bool q_v = false;              // compare Q_v, and v against length_scale³
  bool q_r = false;              // compare Q_r (and Q_net) at every pose
  bool q_r_at_zero = false;      // compare Q_r only where y_o = 0 (the key of the draws is the same)
  bool q_net = true;
};

struct Tally {
  std::size_t compared = 0, feasible = 0, excluded = 0, excluded_differ = 0;
  std::map<std::string, std::size_t> excluded_by;
  double max_ds = 0, max_dq = 0;
  double n_dot_at_max_ds = 1;  // |n·x_g| of the wall where |Δs| is largest
  double band = kSlack;
  bool grazing = false;
  void print(const char* what) const {
    std::printf("[robustness] %s: %zu poses compared (%zu feasible in both), %zu excluded within %g%s of a boundary",
                what, compared, feasible, excluded, band, grazing ? " (or twice the s tolerance)" : "");
    for (const auto& [k, n] : excluded_by) std::printf(" [%s: %zu]", k.c_str(), n);
    if (excluded > 0) std::printf(", of which %zu have different verdicts", excluded_differ);
    std::printf("; max |Δs| %.3g mm (on a wall with |n·x_g| = %.3g), max |Δmeasure| %.3g\n", max_ds,
                n_dot_at_max_ds, max_dq);
    std::fflush(stdout);
  }
};

// Compares pose (ti, yi) of A with pose (ti + shift, yi) of B for every design, wherever
// both are on the grid and neither is within 1e-9 of a boundary (those are counted).
void compare_parts(const PreparedPart& a, const std::vector<std::vector<PoseOutcome>>& oa, const PreparedPart& b,
                   const std::vector<std::vector<PoseOutcome>>& ob, const Job& ja, const Job& jb, const PoseGrid& ga,
                   const PoseGrid& gb, std::size_t shift, const Compare& cmp, Tally& t) {
  grasp::QualityWorkspace qws;
  const std::size_t ny = ga.y_o.size();
  t.band = cmp.band;
  t.grazing = cmp.grazing;
  ASSERT_EQ(ny, gb.y_o.size());
  const std::vector<Vec2> ca = section_corners(a), cb = section_corners(b);
  for (std::size_t ti = 0; ti + shift < ga.theta.size(); ++ti) {
    const std::size_t tj = ti + shift;
    const std::vector<double> la = corner_laterals(ca, ga.theta[ti]), lb = corner_laterals(cb, gb.theta[tj]);
    for (std::size_t di = 0; di < ja.finger.d_f.size(); ++di) {
      for (std::size_t yi = 0; yi < ny; ++yi) {
        const PoseOutcome& x = oa[di][ti * ny + yi];
        const PoseOutcome& z = ob[di][tj * ny + yi];
        const std::string where = "design " + std::to_string(ja.finger.d_f[di]) + " theta " +
                                  std::to_string(ga.theta[ti]) + "/" + std::to_string(gb.theta[tj]) + " y_o " +
                                  std::to_string(ga.y_o[yi]);
        expect_finite(x, where);
        expect_finite(z, where);
        const Vec3 x_g(std::cos(ga.theta[ti]), std::sin(ga.theta[ti]), 0);
        // |s_i| tolerances: with `grazing`, the noise a wall at |n·x_g| gives; the band is at
        // least twice the largest (a pose's margins are differences of s's).
        std::array<double, 3> tol{cmp.length_tol, cmp.length_tol, cmp.length_tol};
        double band = cmp.band;
        if (cmp.grazing && x.check != Check::no_contact) {
          for (std::size_t i = 0; i < 3; ++i) {
            tol[i] = cmp.length_tol / std::max(std::abs(a.n_out(x.face[i]).dot(x_g)), 1e-6);
            band = std::max(band, 2 * tol[i]);
          }
        }
        const Margins ma = margins_of(a, ja, la, ga.theta[ti], ga.y_o[yi], ja.finger.d_f[di], x, qws);
        const Margins mb = margins_of(b, jb, lb, gb.theta[tj], gb.y_o[yi], jb.finger.d_f[di], z, qws);
        const char* near = ma.nearest(band) ? ma.nearest(band) : mb.nearest(band);
        if (near != nullptr) {
          ++t.excluded;
          ++t.excluded_by[near];
          t.excluded_differ += x.check != z.check;
          continue;
        }
        ++t.compared;
        ASSERT_STREQ(check_name(x.check), check_name(z.check)) << where;
        if (x.check == Check::no_contact) continue;
        const double k = cmp.length_scale;
        double worst_tol = cmp.length_tol;
        for (std::size_t i = 0; i < 3; ++i) {
          const double n_dot = std::abs(a.n_out(x.face[i]).dot(x_g));
          worst_tol = std::max(worst_tol, tol[i]);
          const double ds = std::abs(z.s[i] / k - x.s[i]);
          if (ds > t.max_ds) t.max_ds = ds, t.n_dot_at_max_ds = n_dot;
          ASSERT_LE(ds, tol[i]) << where << " s" << i + 1 << " " << x.s[i] << " vs " << z.s[i];
        }
        if (x.check != Check::contact_feasibility) {
          const double tol = cmp.grazing ? 2 * worst_tol : cmp.length_tol;
          ASSERT_LE(std::abs(z.h / k - x.h), tol) << where << " h " << x.h << " vs " << z.h;
        }
        if (!x.feasible()) continue;
        ++t.feasible;
        auto same = [&](double p, double q, const char* what) {
          t.max_dq = std::max(t.max_dq, std::abs(p - q));
          ASSERT_LE(std::abs(p - q), cmp.measure_tol) << where << " " << what << " " << p << " vs " << q;
        };
        same(x.m.q_fc, z.m.q_fc, "Q_fc");
        same(x.m.q_com, z.m.q_com, "Q_com");
        if (cmp.q_v) {
          same(x.m.q_v, z.m.q_v, "Q_v");
          const double ratio = z.m.v / (x.m.v * k * k * k);
          ASSERT_NEAR(ratio, 1.0, cmp.measure_tol) << where << " v scales as length³";
        }
        if (cmp.q_r || (cmp.q_r_at_zero && ga.y_o[yi] == 0.0)) same(x.m.q_r, z.m.q_r, "Q_r");
        if (cmp.q_net) same(x.m.q_net, z.m.q_net, "Q_net");
      }
    }
  }
}

// ---------------------------------------------------------------------------------------
// Slow references for SPEC §3–4 on a mesh

// sup of s over the points of the exact section at z_c whose lateral offset lies in the open
// strip (lo, hi), by clipping every triangle's crossing with the plane: no section, no sort.
std::optional<double> slow_strip_sup(const TriangleMesh& m, double z_c, double theta, double lo, double hi) {
  const double c = std::cos(theta), sn = std::sin(theta);
  std::optional<double> best;
  for (const Triangle& t : m.triangles) {
    std::vector<Vec2> pts;
    int on = 0;
    for (int i = 0; i < 3; ++i) {
      const Vec3& p = m.vertices[t[i]];
      const Vec3& q = m.vertices[t[(i + 1) % 3]];
      if (p.z() == z_c) {
        pts.push_back(p.head<2>());
        ++on;
      }
      if ((p.z() - z_c) * (q.z() - z_c) < 0) {
        const double u = (z_c - p.z()) / (q.z() - p.z());
        pts.push_back(p.head<2>() + u * (q - p).head<2>());
      }
    }
    if (pts.empty() || on == 3) continue;
    auto ls = [&](const Vec2& v) { return std::pair{-v.x() * sn + v.y() * c, v.x() * c + v.y() * sn}; };
    auto [l0, s0] = ls(pts.front());
    auto [l1, s1] = ls(pts.back());
    if (l0 > l1) std::swap(l0, l1), std::swap(s0, s1);
    if (l0 == l1) {
      if (l0 > lo && l0 < hi) best = std::max({best.value_or(-INFINITY), s0, s1});
      continue;
    }
    if (!(l0 < hi && l1 > lo)) continue;
    const double a = std::max(l0, lo), b = std::min(l1, hi);
    const double sa = s0 + (s1 - s0) * ((a - l0) / (l1 - l0));
    const double sb = s0 + (s1 - s0) * ((b - l0) / (l1 - l0));
    best = std::max({best.value_or(-INFINITY), sa, sb});
  }
  return best;
}

struct SlowPose {
  Check check = Check::no_contact;
  std::array<double, 3> s{};
  double h = 0;
  double q_fc = 0, q_com = 0;
};

// SPEC §3–4 checks 1–3 and 5 by brute-force Möller–Trumbore over every triangle, the
// clipped strip above and the LP on the contacts it gives.
SlowPose slow_pose(const PreparedPart& p, const Job& job, double theta, double y, double d_f, double edge_eps,
                   grasp::QualityWorkspace& qws) {
  const Vec3 x_g(std::cos(theta), std::sin(theta), 0), y_g(-std::sin(theta), std::cos(theta), 0);
  const double lat[3] = {y, y + d_f / 2, y - d_f / 2};
  LineHit h[3];
  SlowPose out;
  for (int i = 0; i < 3; ++i) {
    const LineHits lh = extreme_hits_bruteforce(p.part.mesh_O, lat[i] * y_g + Vec3(0, 0, p.z_c), x_g, edge_eps);
    h[i] = i == 0 ? lh.first : lh.last;
    if (!h[i].hit) return out;
    out.s[static_cast<std::size_t>(i)] = h[i].s;
  }
  if (std::abs(h[1].s - h[2].s) > job.finger.contact_tolerance + kSlack) {
    out.check = Check::contact_feasibility;
    return out;
  }
  const std::optional<double> sup = slow_strip_sup(p.part.mesh_O, p.z_c, theta, y - d_f / 2, y + d_f / 2);
  out.h = sup ? *sup - std::max(h[1].s, h[2].s) : 0.0;
  if (out.h > job.finger.tip_depth.front() + kSlack) {
    out.check = Check::base_collision;
    return out;
  }
  grasp::QualityRequest req;
  for (int i = 0; i < 3; ++i) {
    req.contacts[static_cast<std::size_t>(i)].p_O = lat[i] * y_g + Vec3(0, 0, p.z_c) + h[i].s * x_g;
    req.contacts[static_cast<std::size_t>(i)].n_O = -h[i].n_out_O;
  }
  grasp::QualityResult qr;
  const grasp::LpStatus st = grasp::evaluate(*p.model, qws, req, qr);
  out.check = st == grasp::LpStatus::optimal && qr.rank() == 6 && qr.force_closure() ? Check::feasible
                                                                                     : Check::force_closure;
  out.q_fc = qr.q_fc;
  out.q_com = qr.q_com;
  return out;
}

// Q_com of a three-contact grasp whose normals all lie in the contact plane (SPEC §6): the
// vertical forces of λ = −G⁺w are the barycentric coordinates of the COM's projection in the
// triangle of the contacts (the other components of the minimum-norm λ vanish), so
// Q_com = 1 / (3·max|b_i|).
double q_com_by_hand(const Vec2& p1, const Vec2& p2, const Vec2& p3, const Vec2& com) {
  const double area = cross2(p1, p2, p3);
  const double b1 = cross2(com, p2, p3) / area, b2 = cross2(p1, com, p3) / area, b3 = cross2(p1, p2, com) / area;
  return std::min(1.0, 1.0 / (3.0 * std::max({std::abs(b1), std::abs(b2), std::abs(b3)})));
}

// ---------------------------------------------------------------------------------------
// 1. Slivers

// A 60 × 40 mm rectangle whose +x face carries three spikes 1e-4 mm wide and a notch:
//   L: base y ∈ [0.5, 0.5001], 5 mm long (more than h_t = 3), its tip cut flat 2e-5 mm wide
//      (the two wall triangles there are 20 mm × 2e-5 mm: aspect ratio 1e6);
//   A: base [5.49995, 5.50005], apex (32.5, 5.5): 2.5 mm long;
//   S: base [7.5, 7.5001], apex (32, 7.50005): 2 mm long;
//   N: a V notch from (30, −6.5) to (28, −6) to (30, −5.5).
// The section vertices at y = 0.5, 5.5 (A's apex), 7.5, −5.5, −6 and −6.5 lie on tip lines of
// the θ = 0 grid (tips at y_o ± d_f/2, y_o integer).
std::vector<Vec2> sliver_polygon() {
  return {{-30, -20}, {30, -20},    {30, -6.5},    {28, -6},      {30, -5.5},  {30, 0.5},
          {35, 0.50004}, {35, 0.50006}, {30, 0.5001}, {30, 5.49995}, {32.5, 5.5}, {30, 5.50005},
          {30, 7.5},  {32, 7.50005}, {30, 7.5001},  {30, 20},      {-30, 20}};
}

struct Feature {
  double lo, hi, peak;  // lateral range of a spike's base at θ = 0, its largest x
};
const Feature kSpikes[] = {{0.5, 0.5001, 35}, {5.49995, 5.50005, 32.5}, {7.5, 7.5001, 32}};

// The θ = 0 verdict of the sliver part, by hand (SPEC §3–4; frame O is the file's, as the COM
// is given at the origin). Finger 2 meets x = 32.5 at A's apex, 28 + 4|y + 6| in the notch and
// x = 30 elsewhere; at y = 0.5, 7.5, −5.5 and −6.5 the line passes through a vertex where the
// x face and a spike's or the notch's side meet at s = 30, and the x face (n·x_g = 1, facing
// finger 2 most) is the contact. The base check's sup is 30 (the face) or the peak of a spike
// whose base meets the open strip between the tips: it fails for L alone (5 > 3 mm); a strip
// that ends exactly at L's base vertex y = 0.5 from below sees the face only (sup 30).
Check sliver_verdict_by_hand(double y, double d_f, double& s2, double& s3, double& h) {
  const double l2 = y + d_f / 2, l3 = y - d_f / 2;
  auto s_of = [](double l) {
    if (l == 5.5) return 32.5;
    if (l > -6.5 && l < -5.5) return 28 + 4 * std::abs(l + 6);
    return 30.0;
  };
  s2 = s_of(l2), s3 = s_of(l3);
  if (std::abs(s2 - s3) > 0.1) return Check::contact_feasibility;
  double sup = 30;
  for (const Feature& f : kSpikes) {
    if (f.lo < l2 && f.hi > l3) sup = std::max(sup, f.peak);
  }
  h = sup - std::max(s2, s3);
  return h > 3 ? Check::base_collision : Check::feasible;
}

struct SlowTally {
  std::size_t compared = 0, feasible = 0, on_spike = 0;
};

// Every pose of the grid against the slow reference. Its barycentric bounds are widened by
// 1e-10 on lines through vertices (at θ = 0, or everywhere with `widen_everywhere`) so that
// rounding cannot make it miss both faces at an edge; elsewhere they are exact.
SlowTally against_slow_reference(const PreparedPart& p, const Job& job, const PoseGrid& grid,
                                 const std::vector<std::vector<PoseOutcome>>& out, bool widen_everywhere) {
  grasp::QualityWorkspace qws;
  SlowTally t;
  for (std::size_t di = 0; di < job.finger.d_f.size(); ++di) {
    const double d_f = job.finger.d_f[di];
    for (std::size_t k = 0; k < grid.size(); ++k) {
      const double theta = grid.theta_of(k), y = grid.y_o_of(k);
      const PoseOutcome& o = out[di][k];
      const std::string where = "d_f " + std::to_string(d_f) + " theta " + std::to_string(theta) + " y_o " +
                                std::to_string(y);
      expect_finite(o, where);
      const SlowPose ref = slow_pose(p, job, theta, y, d_f, widen_everywhere || theta == 0.0 ? 1e-10 : 0.0, qws);
      ++t.compared;
      EXPECT_STREQ(check_name(o.check), check_name(ref.check)) << where;
      if (o.check != ref.check || o.check == Check::no_contact) continue;
      for (std::size_t i = 0; i < 3; ++i) EXPECT_NEAR(o.s[i], ref.s[i], 1e-9) << where;
      // Tips on the long sides of a spike (the only faces beyond x = 30 with normals ≈ ±y).
      const std::vector<Contact> cs = pose_contacts(p, GraspPose{theta, y}, with_three_contacts(FingerShape{}, d_f), o);
      for (std::size_t i = 1; i < 3; ++i) t.on_spike += cs[i].p_O.x() > 30 + 1e-9 && std::abs(cs[i].n_O.y()) > 0.99;
      if (o.check == Check::contact_feasibility) continue;
      EXPECT_NEAR(o.h, ref.h, 1e-9) << where;
      if (!o.feasible()) continue;
      ++t.feasible;
      EXPECT_NEAR(o.m.q_fc, ref.q_fc, 1e-9) << where;
      EXPECT_NEAR(o.m.q_com, ref.q_com, 1e-9) << where;
    }
  }
  return t;
}

TEST(Robustness, SliverSpikesAndVertexContactsMatchHandAndSlowReference) {
  Job job;
  job.method = Method::paper;  // SPEC §§1–9
  job.finger.d_f = {5, 8, 15};
  const TriangleMesh mesh = extrude_simple(sliver_polygon(), -10, 10);
  // The sliver faces survive loading: nothing is welded or dropped.
  const PreparedPart p = prepared("sliver", mesh, job, Vec3::Zero());
  ASSERT_EQ(p.part.mesh_O.triangles.size(), mesh.triangles.size());
  ASSERT_EQ(p.part.validation.degenerate_faces, 0u);
  ASSERT_EQ(p.part.bbox_O.min, Vec3(-30, -20, -10));  // O is the file frame
  ASSERT_EQ(p.part.bbox_O.max, Vec3(35, 20, 10));
  EXPECT_TRUE(p.part.validation.volume_trustworthy());
  double worst_aspect = 0;
  for (const Triangle& t : mesh.triangles) {
    const Vec3 &a = mesh.vertices[t[0]], &b = mesh.vertices[t[1]], &c = mesh.vertices[t[2]];
    const double longest = std::max({(b - a).norm(), (c - b).norm(), (a - c).norm()});
    worst_aspect = std::max(worst_aspect, longest * longest / (b - a).cross(c - a).norm());
  }
  EXPECT_GT(worst_aspect, 0.99e6);

  const PoseGrid grid = make_grid(job.grasp_space);
  const auto out = all_outcomes(p, job, grid);
  const std::size_t ny = grid.y_o.size();

  // θ = 0 by hand, including every tip that lands on a vertex.
  std::size_t on_vertex = 0, feasible0 = 0, feasible_on_vertex = 0;
  for (std::size_t di = 0; di < job.finger.d_f.size(); ++di) {
    const double d_f = job.finger.d_f[di];
    for (std::size_t yi = 0; yi < ny; ++yi) {
      const double y = grid.y_o[yi];
      const PoseOutcome& o = out[di][yi];  // θ index 0
      double s2 = 0, s3 = 0, h = 0;
      const Check want = sliver_verdict_by_hand(y, d_f, s2, s3, h);
      const std::string where = "d_f " + std::to_string(d_f) + " y_o " + std::to_string(y);
      bool vertex = false;
      for (double l : {y + d_f / 2, y - d_f / 2}) {
        vertex = vertex || l == 0.5 || l == 5.5 || l == 7.5 || l == -5.5 || l == -6 || l == -6.5;
      }
      on_vertex += vertex;
      ASSERT_STREQ(check_name(o.check), check_name(want)) << where;
      EXPECT_EQ(o.s[0], -30.0) << where;
      EXPECT_EQ(o.s[1], s2) << where;
      EXPECT_EQ(o.s[2], s3) << where;
      if (want == Check::contact_feasibility) continue;
      EXPECT_NEAR(o.h, h, 1e-12) << where;
      if (want != Check::feasible) continue;
      ++feasible0;
      feasible_on_vertex += vertex;
      // Normals ±x: frictionless equilibrium needs λ_1 = λ_2 + λ_3 and λ_2 = λ_3, so the
      // smallest normal force is 3/4 of the largest: Q_fc = 0.75 (SPEC §9's object 1 too).
      EXPECT_NEAR(o.m.q_fc, 0.75, 1e-12) << where;
      const double q_com = q_com_by_hand({-30, y}, {30, y + d_f / 2}, {30, y - d_f / 2}, {0, 0});
      EXPECT_NEAR(o.m.q_com, q_com, 1e-12) << where;
      EXPECT_NEAR(q_com, 1 / (3 * std::max(0.5, 0.25 + std::abs(y) / d_f)), 1e-15);
    }
  }
  std::printf("[robustness] sliver at θ = 0: %zu poses with a tip on a section vertex, %zu of %zu feasible poses\n",
              on_vertex, feasible_on_vertex, feasible0);
  EXPECT_GE(on_vertex, 15u);
  EXPECT_GE(feasible_on_vertex, 8u);
  EXPECT_GE(feasible0, 30u);

  const SlowTally st = against_slow_reference(p, job, grid, out, false);
  std::printf("[robustness] sliver: %zu poses against the slow reference, %zu feasible, %zu tips on a spike's "
              "side\n", st.compared, st.feasible, st.on_spike);
  EXPECT_GT(st.on_spike, 50u);  // the 1e-4 mm spikes are met by tip lines at other θ
  EXPECT_GT(st.feasible, feasible0);
}

TEST(Robustness, ContactPlaneThroughARingOfVertices) {
  // The sliver part again, its walls split at z = 5 = z_top − δ: the contact plane runs
  // through a ring of vertices and along the horizontal edges between them, so every tip line
  // meets the mesh exactly on an edge or at a vertex, and the section gains zero-length pieces
  // (triangles touching the plane at one vertex) and duplicated ones (the edge from below and
  // from above). The same verdicts as the unsplit part, and s, h and the measures to 1e-12
  // (the unsplit walls' diagonals cut the plane at rounded points, and the wall normals come
  // from other triangles); and the slow reference agrees with its barycentric bounds widened
  // everywhere.
  Job job;
  job.method = Method::paper;  // SPEC §§1–9
  job.finger.d_f = {5, 8, 15};
  const PreparedPart plain = prepared("sliver", extrude_simple(sliver_polygon(), -10, 10), job, Vec3::Zero());
  const PreparedPart ring = prepared("sliver", extrude_simple(sliver_polygon(), -10, 10, {5.0}), job, Vec3::Zero());
  ASSERT_EQ(ring.z_c, 5.0);
  std::size_t points = 0;
  for (const SectionSegment& g : ring.section.segments) points += g.a == g.b;
  EXPECT_GT(points, 0u);
  EXPECT_GT(ring.section.segments.size(), plain.section.segments.size());
  const PoseGrid grid = make_grid(job.grasp_space);
  const auto op = all_outcomes(plain, job, grid);
  const auto orr = all_outcomes(ring, job, grid);
  std::size_t feasible = 0;
  for (std::size_t di = 0; di < op.size(); ++di) {
    for (std::size_t k = 0; k < grid.size(); ++k) {
      const PoseOutcome &a = op[di][k], &b = orr[di][k];
      const std::string where = "d_f " + std::to_string(job.finger.d_f[di]) + " theta " +
                                std::to_string(grid.theta_of(k)) + " y_o " + std::to_string(grid.y_o_of(k));
      ASSERT_STREQ(check_name(a.check), check_name(b.check)) << where;
      if (a.check == Check::no_contact) continue;
      for (std::size_t i = 0; i < 3; ++i) ASSERT_NEAR(a.s[i], b.s[i], 1e-12) << where;
      if (a.check == Check::contact_feasibility) continue;
      ASSERT_NEAR(a.h, b.h, 1e-12) << where;
      if (!a.feasible()) continue;
      ++feasible;
      for (auto [x, y] : {std::pair{a.m.q_fc, b.m.q_fc}, {a.m.q_com, b.m.q_com}, {a.m.q_r, b.m.q_r},
                          {a.m.q_v, b.m.q_v}, {a.m.q_net, b.m.q_net}}) {
        ASSERT_NEAR(x, y, 1e-12) << where;
      }
    }
  }
  const SlowTally st = against_slow_reference(ring, job, grid, orr, true);
  std::printf("[robustness] vertex ring: %zu poses the same as on the unsplit part (%zu feasible), %zu against the "
              "slow reference\n", grid.size() * op.size(), feasible, st.compared);
  EXPECT_GT(feasible, 50u);
}

// ---------------------------------------------------------------------------------------
// 2. Tiny and huge parts

// Every length setting times s, as a user scaling a job to a part s times the size would.
Job scaled_job(Job job, double s) {
  job.grasp_space.depth *= s;
  job.grasp_space.y_o = {job.grasp_space.y_o.from * s, job.grasp_space.y_o.to * s, job.grasp_space.y_o.step * s};
  for (double& d : job.finger.d_f) d *= s;
  for (double& h : job.finger.tip_depth.values) h *= s;
  job.finger.contact_tolerance *= s;
  job.quality.robustness.sigma_y *= s;
  return job;
}

// A box's closed form (SPEC §4–6), at θ = 0 with its x faces 2a apart and y faces 2b apart,
// centred on the COM: finger 1 meets x = −a, both tips x = +a when |y_o| + d_f/2 ≤ b; the
// base check sees only the face (h = 0); Q_fc = 0.75 (as for the sliver part); the vertical
// forces of λ = −G⁺w are the COM's barycentric coordinates (1/2, 1/4 − y/d_f, 1/4 + y/d_f),
// so Q_com = 2/3 while |y_o| ≤ d_f/4 and 1/(3(1/4 + |y_o|/d_f)) beyond. At θ ≠ 0 two tips on
// one face differ by d_f·tan(angle to its normal) > τ except within about τ/d_f rad of a face
// normal; there, as at θ = 0, the normal forces balance along that normal (λ_1 = λ_2 + λ_3:
// Q_fc ≤ 0.75) and the COM lies midway between the faces (b_1 = 1/2: Q_com ≤ 2/3). The other
// feasible grasps have the tips on two faces either side of a corner, their s equal within τ
// by chance: normals ±x and ±y admit no frictionless equilibrium, and their Q_net is checked
// to be lower. So with weights (½, ½, 0, 0) the best grasp is (θ, y_o) = (0, 0) (ties go to
// smaller |y_o|, then θ) with Q_net = ½(0.75 + 2/3) = 17/24 for every d_f, FS = 17/24 and
// d_f* = the smallest design.
// `exact`: the corners are exactly where the tips land (no scaling); counts the corner grasps
// into `corner_grasps`.
void expect_box_closed_form(const PreparedPart& p, const Job& job, const SearchResult& r, double a, double b,
                            const std::string& what, bool exact, std::size_t& corner_grasps) {
  const PoseGrid& g = r.grid;
  const std::size_t ny = g.y_o.size();
  for (std::size_t di = 0; di < r.designs.size(); ++di) {
    const double d_f = r.designs[di].d_f;
    std::size_t want_feasible = 0, corner_hits = 0, corner_misses = 0;
    for (std::size_t yi = 0; yi < ny; ++yi) {
      const double y = g.y_o[yi];
      const PoseOutcome& o = r.outcomes.at(0, di, yi);
      const std::string where = what + " d_f " + std::to_string(d_f) + " y_o " + std::to_string(y);
      expect_finite(o, where);
      const bool touches = std::abs(y) + d_f / 2 <= b;
      // A tip exactly on a corner in exact arithmetic (26/2 + 5 = 18) may, once the part and
      // settings are scaled by a non-power of 2, pass an ulp outside it: no slack (SPEC §3).
      const bool on_corner = std::abs(std::abs(y) + d_f / 2 - b) <= 1e-12 * b;
      if (on_corner && o.check == Check::no_contact) {
        ++corner_misses;
        continue;
      }
      corner_hits += on_corner;
      ASSERT_STREQ(check_name(o.check), check_name(touches ? Check::feasible : Check::no_contact)) << where;
      if (!touches) continue;
      ++want_feasible;
      EXPECT_NEAR(o.s[0], -a, 1e-12 * a) << where;
      EXPECT_NEAR(o.s[1], a, 1e-12 * a) << where;
      EXPECT_NEAR(o.s[2], a, 1e-12 * a) << where;
      EXPECT_NEAR(o.h, 0.0, 1e-12 * a) << where;
      EXPECT_NEAR(o.m.q_fc, 0.75, 1e-9) << where;
      EXPECT_NEAR(o.m.q_com, 1 / (3 * std::max(0.5, 0.25 + std::abs(y) / d_f)), 1e-9) << where;
      EXPECT_NEAR(o.m.q_com, q_com_by_hand({-a, y}, {a, y + d_f / 2}, {a, y - d_f / 2}, {0, 0}), 1e-9) << where;
    }
    if (corner_hits + corner_misses > 0) {
      std::printf("[robustness] %s d_f %g: tips exactly on the corner: %zu hit it, %zu missed by rounding\n",
                  what.c_str(), d_f, corner_hits, corner_misses);
    }
    if (exact) {
      EXPECT_EQ(corner_misses, 0u) << what;
    }
    const PartDesignSummary& s = r.summaries[di].parts[0];
    ASSERT_GE(s.feasible, want_feasible) << what;
    ASSERT_TRUE(s.best.has_value()) << what;
    EXPECT_EQ(g.theta_of(*s.best), 0.0) << what << " d_f " << d_f;
    EXPECT_EQ(g.y_o_of(*s.best), 0.0) << what << " d_f " << d_f;
    const Measures& m = r.outcomes.at(0, di, *s.best).m;
    EXPECT_NEAR(m.q_net, 17.0 / 24.0, 1e-9) << what;
    EXPECT_NEAR(r.summaries[di].score, 17.0 / 24.0, 1e-9) << what;
    // Every other feasible grasp has both tips on one face within τ/d_f rad of its normal,
    // or the tips on two faces either side of a corner (their s equal within τ by chance):
    // no frictionless equilibrium there, and a lower Q_net.
    for (std::size_t k = ny; k < g.size(); ++k) {
      const PoseOutcome& o = r.outcomes.at(0, di, k);
      if (!o.feasible()) continue;
      const std::string where = what + " d_f " + std::to_string(d_f) + " theta " + std::to_string(g.theta_of(k)) +
                                " y_o " + std::to_string(g.y_o_of(k));
      if (p.n_out(o.face[1]) == p.n_out(o.face[2])) {
        double off = INFINITY;
        for (int q = 0; q <= 4; ++q) off = std::min(off, std::abs(g.theta_of(k) - q * M_PI / 2));
        EXPECT_LE(std::tan(off) * d_f, job.finger.contact_tolerance + 1e-9) << where;
      } else {
        ++corner_grasps;
        EXPECT_EQ(p.n_out(o.face[1]).dot(p.n_out(o.face[2])), 0.0) << where;
      }
      EXPECT_LT(o.m.q_net, 17.0 / 24.0 - 1e-6) << where;
    }
  }
  ASSERT_TRUE(r.chosen.has_value()) << what;
  EXPECT_EQ(*r.chosen, 0u) << what;
}

TEST(Robustness, TinyAndHugeBoxesMatchTheClosedFormAndEachOther) {
  // 60 × 36 × 18 mm, and the same box at 1/60 (1 mm long) and 100/3 (2 m long), every
  // length setting scaled with it; d_f = 26 puts a tip exactly on the box's corner at y_o = ±5.
  Job base;
  base.method = Method::paper;  // SPEC §§1–9
  base.finger.d_f = {5, 11, 26};
  const double scales[] = {1.0, 1.0 / 60.0, 100.0 / 3.0};
  std::vector<Job> jobs;
  std::vector<PreparedPart> parts;
  std::vector<std::vector<std::vector<PoseOutcome>>> outs;
  for (double s : scales) {
    Job job = scaled_job(base, s);
    job.quality.weights = {0.5, 0.5, 0, 0, 0.0};
    const TriangleMesh box = test::box_mesh(60 * s, 36 * s, 18 * s, Vec3(7, -3, 2) * s);
    parts.push_back(prepared("box", box, job));
    // 2 m is a plausible size; 1 mm is under the 1.5 mm of issue 13, so it warns (units) and
    // nothing else.
    if (s < 1) {
      ASSERT_EQ(parts.back().part.warnings.size(), 1u) << s;
      EXPECT_EQ(parts.back().part.warnings[0].code, "units");
    } else {
      EXPECT_TRUE(parts.back().part.warnings.empty()) << s;
    }
    SearchOptions one;
    one.threads = 1;
    const SearchResult r = run_search({parts.back()}, job, one);
    std::size_t corner_grasps = 0;
    expect_box_closed_form(parts.back(), job, r, 30 * s, 18 * s, "box x" + std::to_string(s), s == 1.0, corner_grasps);
    EXPECT_GT(corner_grasps, 0u);
    // Default weights: Q_r and Q_v too. Q_v and v/v_std are scale-free (v = sqrt det GGᵀ
    // scales as s³, as v_std does); Q_r's draws are keyed on (θ, y_o), the same only at y_o = 0.
    Job dflt = scaled_job(base, s);
    outs.push_back(all_outcomes(parts.back(), dflt, make_grid(dflt.grasp_space)));
    jobs.push_back(dflt);
  }
  for (std::size_t i = 1; i < 3; ++i) {
    Compare cmp;
    cmp.length_scale = scales[i];
    cmp.q_v = true;
    cmp.q_r_at_zero = true;
    cmp.q_net = false;
    Tally t;
    compare_parts(parts[0], outs[0], parts[i], outs[i], jobs[0], jobs[i], make_grid(jobs[0].grasp_space),
                  make_grid(jobs[i].grasp_space), 0, cmp, t);
    t.print(i == 1 ? "box 1 mm vs 60 mm" : "box 2 m vs 60 mm");
    EXPECT_GT(t.feasible, 50u);
    EXPECT_LE(t.excluded, t.compared / 100);
  }
}

TEST(Robustness, TwoMetreBoxWithDefaultSettings) {
  // A 2000 × 1200 × 600 mm box with the default job (d_f 5 … 33 mm, y_o ±10 mm, depth 5 mm)
  // except the weights: the closed form above, for designs 60 to 400 times smaller than it.
  Job job;
  job.method = Method::paper;  // SPEC §§1–9
  job.quality.weights = {0.5, 0.5, 0, 0, 0.0};
  const PreparedPart p = prepared("big", test::box_mesh(2000, 1200, 600, Vec3(-1000, 250, 40)), job);
  SearchOptions one;
  one.threads = 1;
  const SearchResult r = run_search({p}, job, one);
  std::size_t corner_grasps = 0;
  expect_box_closed_form(p, job, r, 1000, 600, "2 m box", false, corner_grasps);
  EXPECT_TRUE(p.part.warnings.empty());
}

TEST(Robustness, ScaledRandomPartsAgree) {
  // Non-convex prisms scaled by 1/40 and by 40 (every length setting with them): the same
  // verdicts and Q_fc, Q_com, Q_v, v/s³ at every pose (SPEC's measures are scale-free).
  std::mt19937_64 rng(7001);
  for (int i = 0; i < 2; ++i) {
    Job job;
    job.method = Method::paper;  // SPEC §§1–9
    job.finger.d_f = {5, 13};
    job.finger.contact_tolerance = 1.0;
    const TriangleMesh mesh = extrude_simple(random_polygon(rng, false), 0, 25);
    const PreparedPart p = prepared("star", mesh, job);
    const PoseGrid g = make_grid(job.grasp_space);
    const auto o = all_outcomes(p, job, g);
    for (double s : {1.0 / 40, 40.0}) {
      const Job js = scaled_job(job, s);
      const PreparedPart q = prepared("star", scaled(mesh, s), js);
      const PoseGrid gs = make_grid(js.grasp_space);
      const auto os = all_outcomes(q, js, gs);
      Compare cmp;
      cmp.length_scale = s;
      cmp.q_v = true;
      cmp.q_r_at_zero = true;
      cmp.q_net = false;
      Tally t;
      compare_parts(p, o, q, os, job, js, g, gs, 0, cmp, t);
      t.print(s < 1 ? "star x1/40" : "star x40");
      EXPECT_GT(t.feasible, 20u);
      EXPECT_LE(t.excluded, t.compared / 100);
    }
  }
}

// ---------------------------------------------------------------------------------------
// 3. Far from the origin in the file

TEST(Robustness, PartsFarFromTheFileOriginGiveTheSameResults) {
  // Frame O is anchored at the COM (SPEC §1), so translating the file changes nothing in
  // exact arithmetic. In floating point each coordinate x + T is rounded to the nearest
  // double, within ulp(T)/2 (ulp = 1.5e-11 mm at 1e5, 1.2e-10 mm at 1e6); the COM is computed
  // relative to the box centre and x + T − COM is exact (Sterbenz), so every vertex of O moves
  // by δ of a few ulp(T) (asserted: ≤ 4). A tip line then meets its wall δ/|n·x_g| further
  // along (n the wall's normal): we allow 4·ulp(T)/|n·x_g| on each s, twice that on h. The
  // normals turn by δ/(edge length), so the measures move by about δ per mm of the smallest
  // edge (the ellipse's 0.8 mm facets): we allow 1e-9 at 1e5 mm and 1e-8 at 1e6 mm (measured
  // at most 8e-11 and 4e-10). Poses within max(1e-9 mm, twice their largest s tolerance) of
  // a length boundary are excluded and counted. Q_r is compared too: its draws are keyed on
  // the same (θ, y_o).
  std::mt19937_64 rng(9002);
  Job job;
  job.method = Method::paper;  // SPEC §§1–9
  job.finger.d_f = {5, 11, 21};
  job.finger.contact_tolerance = 0.5;
  const std::vector<std::pair<std::string, TriangleMesh>> meshes = {
      {"star", extrude_simple(random_polygon(rng, false), -3, 22)},
      {"ellipse", extrude_simple(test::ellipse_polygon(45, 28, 300), 0, 20)},
      {"sliver", extrude_simple(sliver_polygon(), -10, 10)}};
  const PoseGrid g = make_grid(job.grasp_space);
  for (const auto& [name, mesh] : meshes) {
    const PreparedPart p = prepared(name, mesh, job);
    const auto o = all_outcomes(p, job, g);
    for (double far : {1e5, 1e6}) {
      const PreparedPart q = prepared(name, translated(mesh, Vec3(far, -far, far)), job);
      // The frame: the same vertices to ~ulp(T).
      double dv = 0;
      for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
        dv = std::max(dv, (q.part.mesh_O.vertices[i] - p.part.mesh_O.vertices[i]).cwiseAbs().maxCoeff());
      }
      const double ulp = std::nextafter(far, INFINITY) - far;
      EXPECT_LE(dv, 4 * ulp) << name;
      EXPECT_NEAR(q.z_c, p.z_c, 4 * ulp) << name;
      const auto oq = all_outcomes(q, job, g);
      Compare cmp;
      cmp.grazing = true;
      cmp.length_tol = 4 * ulp;
      cmp.measure_tol = far > 5e5 ? 1e-8 : 1e-9;
      cmp.q_v = true;
      cmp.q_r = true;
      Tally t;
      compare_parts(p, o, q, oq, job, job, g, g, 0, cmp, t);
      char moved[32];
      std::snprintf(moved, sizeof moved, "%.3g", dv);
      const std::string what = name + " at " + (far > 5e5 ? "1e6" : "1e5") + " mm (vertices moved " + moved + " mm)";
      t.print(what.c_str());
      EXPECT_GT(t.feasible, 20u) << name;
      EXPECT_LE(t.excluded, t.compared / 100) << name;
    }
  }
}

// ---------------------------------------------------------------------------------------
// 4. Turning a part about z by whole θ steps

TEST(Robustness, TurningAPartByWholeThetaStepsShiftsItsPoseGrid) {
  // SPEC §1 anchors O at the COM; turning the file's mesh about its z axis turns the COM with
  // it, so in O the part turns about O's z axis and the pose (θ, y_o) of the original is the
  // pose (θ + k·Δθ, y_o) of the turned part: same hits s, same h, same verdict, same Q_fc and
  // Q_com (SPEC §5's tangent e_z × n turns with n). Q_r (its draws are keyed on the pose) and
  // Q_v (its standard grasp follows the part's axis-aligned box) rightly change, so their
  // weights are 0 and Q_net = (Q_fc + Q_com)/2, compared to 1e-9. Poses within 1e-9 of a
  // check's boundary in either part are excluded and counted. Parts: random convex and
  // star-shaped prisms, and boxes (faces square to grid angles, where both tips touch one
  // face exactly); half of them turned by rotating the vertices, half through the job's
  // rotate_deg (SPEC §1's R, applied before the COM is found).
  std::mt19937_64 rng(20250107);
  std::uniform_int_distribution<int> uk(1, 40);
  std::uniform_real_distribution<double> uoff(-15, 15), uh(10, 30);
  const double taus[] = {0.1, 0.5, 2.0};
  Tally total;
  int parts = 0;
  for (int i = 0; i < 18; ++i) {
    Job job;
    job.method = Method::paper;  // SPEC §§1–9
    job.finger.d_f = {5, 9, 15};
    job.finger.contact_tolerance = taus[i % 3];
    job.quality.weights = {0.5, 0.5, 0, 0, 0.0};
    const double step = job.grasp_space.theta.step;
    const bool convex = i % 2 == 0;
    const double h = uh(rng);
    // Off the file origin, so that the COM is not on the axis the mesh turns about.
    const Vec3 off(uoff(rng), uoff(rng), uoff(rng));
    const TriangleMesh mesh = i >= 16 ? test::box_mesh(60, 25 + 10 * (i - 16), h, off)
                                      : translated(extrude_simple(random_polygon(rng, convex), 0, h), off);
    const int k = uk(rng);
    const std::string name = "part" + std::to_string(i);
    const PreparedPart a = prepared(name, mesh, job);
    const PreparedPart b = i % 4 < 2 ? prepared(name, turned_about_z(mesh, k * step), job)
                                     : prepared(name, mesh, job, std::nullopt, Vec3(0, 0, k * step * 180 / M_PI));
    const PoseGrid g = make_grid(job.grasp_space);
    const auto oa = all_outcomes(a, job, g);
    const auto ob = all_outcomes(b, job, g);
    Compare cmp;
    Tally t;
    compare_parts(a, oa, b, ob, job, job, g, g, static_cast<std::size_t>(k), cmp, t);
    if (::testing::Test::HasFatalFailure()) return;
    total.compared += t.compared;
    total.feasible += t.feasible;
    total.excluded += t.excluded;
    total.excluded_differ += t.excluded_differ;
    for (const auto& [w, n] : t.excluded_by) total.excluded_by[w] += n;
    if (t.max_ds > total.max_ds) total.max_ds = t.max_ds, total.n_dot_at_max_ds = t.n_dot_at_max_ds;
    total.max_dq = std::max(total.max_dq, t.max_dq);
    ++parts;
  }
  total.print(("turned about z, " + std::to_string(parts) + " random parts").c_str());
  EXPECT_GT(total.compared, 30000u);
  EXPECT_GT(total.feasible, 1000u);
  EXPECT_LT(total.excluded * 100, total.compared);  // fewer than 1 %
}

}  // namespace
}  // namespace fingerforge
