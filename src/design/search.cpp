// The pose × design search (SPEC §2–4, §6, §7, §8).
#include "fingerforge/design/search.hpp"

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_invoke.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <numeric>
#include <span>
#include <sstream>
#include <unordered_map>

#include "fingerforge/contact/ray_mesh.hpp"
#include "fingerforge/core/error.hpp"
#include "fingerforge/core/random_stream.hpp"
#include "fingerforge/core/rules.hpp"

namespace fingerforge {

namespace {

constexpr double kLengthSlack = 1e-9;  // mm, in the accepting direction (SPEC §4)


// How many contacts a shape's tips make: one or two tips on finger 1 and two on finger 2 (SPEC
// §2's three contacts, or a 2 + 2 finger's four, issue 17 §1); another tip list is an InputError.
int contact_count(const FingerShape& shape) {
  const std::size_t n1 = shape.finger_tips(1).size(), n2 = shape.finger_tips(2).size();
  if ((n1 != 1 && n1 != 2) || n2 != 2) {
    throw InputError("finger: the search takes one or two tips on finger 1 and two on finger 2, found " +
                     std::to_string(n1) + " and " + std::to_string(n2));
  }
  return static_cast<int>(n1 + n2);
}

// The lateral offsets of a pose's N tip lines (SPEC §3): finger 1's tips, then finger 2's two
// (CP1, CP2, CP3; with two tips on finger 1 CP1a, CP1b, CP2, CP3).
template <int N>
std::array<double, N> tip_laterals(const GraspPose& pose, const FingerShape& shape) {
  const std::vector<Tip>& f1 = shape.finger_tips(1);
  const std::vector<Tip>& f2 = shape.finger_tips(2);
  FF_ASSERT(f1.size() == N - 2 && f2.size() == 2, "the shape has N contacts (contact_count)");
  std::array<double, N> l{};
  for (int i = 0; i < N - 2; ++i) l[static_cast<std::size_t>(i)] = pose.lateral(f1[static_cast<std::size_t>(i)]);
  l[N - 2] = pose.lateral(f2[0]);
  l[N - 1] = pose.lateral(f2[1]);
  return l;
}

std::string fmt(double v, int precision = 4) {
  std::ostringstream ss;
  ss.precision(precision);
  ss << v;
  return ss.str();
}

}  // namespace

PoseGrid make_grid(const GraspSpaceSettings& space) { return {space.theta.values(), space.y_o.values()}; }

OutcomeTable::OutcomeTable(std::size_t parts, std::size_t designs, std::size_t thetas, std::size_t y_os, bool pose_checks)
    : np_(parts), nd_(designs), nt_(thetas), ny_(y_os), pose_checks_(pose_checks),
      checks_(pose_checks ? parts * designs * thetas * y_os : 0, static_cast<std::uint8_t>(Check::no_contact)),
      feasible_(parts * designs * thetas),
      counts_(parts * designs * kNumChecks),
      row_set_(parts * designs * thetas, 0) {}

void OutcomeTable::count_row(std::size_t part, std::size_t design, std::size_t theta, const RejectionCounts& row) {
  std::uint8_t& set = row_set_[(part * nd_ + design) * nt_ + theta];
  FF_ASSERT(!set, "each row of the outcome table is set once");
  set = 1;
  Count* c = counts_.data() + (part * nd_ + design) * kNumChecks;
  for (int i = 0; i < kNumChecks; ++i) {
    if (row[static_cast<std::size_t>(i)] != 0) c[i].n.fetch_add(row[static_cast<std::size_t>(i)], std::memory_order_relaxed);
  }
}

void OutcomeTable::set_row(std::size_t part, std::size_t design, std::size_t theta, const PoseOutcome* row) {
  auto& f = feasible_[(part * nd_ + design) * nt_ + theta];
  f.clear();
  RejectionCounts n{};
  std::uint8_t* c = !pose_checks_ ? nullptr : checks_.data() + (part * nd_ + design) * nt_ * ny_ + theta * ny_;
  for (std::size_t y = 0; y < ny_; ++y) {
    if (c) c[y] = static_cast<std::uint8_t>(row[y].check);
    ++fingerforge::at(n, row[y].check);
    if (row[y].feasible()) f.emplace_back(static_cast<std::uint32_t>(y), row[y]);
  }
  f.shrink_to_fit();
  count_row(part, design, theta, n);
}

void OutcomeTable::set_row(std::size_t part, std::size_t design, std::size_t theta, const Check* checks,
                           std::vector<std::pair<std::uint32_t, PoseOutcome>> feasible) {
  RejectionCounts n{};
  std::uint8_t* c = !pose_checks_ ? nullptr : checks_.data() + (part * nd_ + design) * nt_ * ny_ + theta * ny_;
  for (std::size_t y = 0; y < ny_; ++y) {
    if (c) c[y] = static_cast<std::uint8_t>(checks[y]);
    ++fingerforge::at(n, checks[y]);
  }
  FF_ASSERT(feasible.size() == fingerforge::at(n, Check::feasible), "a row's feasible outcomes are its feasible checks");
  feasible.shrink_to_fit();
  feasible_[(part * nd_ + design) * nt_ + theta] = std::move(feasible);
  count_row(part, design, theta, n);
}

Check OutcomeTable::check(std::size_t part, std::size_t design, std::size_t pose) const {
  FF_ASSERT(pose_checks_, "a rejected pose's check is read from the store (this table keeps no pose checks)");
  return static_cast<Check>(checks_[(part * nd_ + design) * nt_ * ny_ + pose]);
}

const PoseOutcome* OutcomeTable::find(std::size_t part, std::size_t design, std::size_t pose) const {
  const auto& f = feasible_[(part * nd_ + design) * nt_ + pose / ny_];
  const auto y = static_cast<std::uint32_t>(pose % ny_);
  const auto it = std::lower_bound(f.begin(), f.end(), y, [](const auto& e, std::uint32_t v) { return e.first < v; });
  return it != f.end() && it->first == y ? &it->second : nullptr;
}

RejectionCounts OutcomeTable::rejected(std::size_t part, std::size_t design) const {
  RejectionCounts r{};
  const Count* c = counts_.data() + (part * nd_ + design) * kNumChecks;
  for (int i = 1; i < kNumChecks; ++i) r[static_cast<std::size_t>(i)] = c[i].n.load(std::memory_order_relaxed);
  const std::uint8_t* set = row_set_.data() + (part * nd_ + design) * nt_;
  fingerforge::at(r, Check::no_contact) += static_cast<std::size_t>(std::count(set, set + nt_, 0)) * ny_;
  return r;
}

std::size_t OutcomeTable::feasible_count(std::size_t part, std::size_t design) const {
  return counts_[(part * nd_ + design) * kNumChecks].n.load(std::memory_order_relaxed);
}

PoseOutcome OutcomeTable::at(std::size_t part, std::size_t design, std::size_t pose) const {
  if (const PoseOutcome* o = find(part, design, pose)) return *o;
  PoseOutcome o;
  o.check = check(part, design, pose);  // asserts the table keeps pose checks
  return o;
}

void OutcomeTable::copy_design(const OutcomeTable& from, std::size_t from_design, std::size_t to_design) {
  FF_ASSERT(from.np_ == np_ && from.nt_ == nt_ && from.ny_ == ny_, "outcome tables of one grid and part list");
  for (std::size_t p = 0; p < np_; ++p) {
    if (pose_checks_) {
      FF_ASSERT(from.pose_checks_, "pose checks are copied from a table that keeps them");
      const std::uint8_t* c = from.checks_.data() + (p * from.nd_ + from_design) * nt_ * ny_;
      std::copy(c, c + nt_ * ny_, checks_.data() + (p * nd_ + to_design) * nt_ * ny_);
    }
    for (std::size_t t = 0; t < nt_; ++t) {
      feasible_[(p * nd_ + to_design) * nt_ + t] = from.feasible_[(p * from.nd_ + from_design) * nt_ + t];
      row_set_[(p * nd_ + to_design) * nt_ + t] = from.row_set_[(p * from.nd_ + from_design) * nt_ + t];
    }
    for (int i = 0; i < kNumChecks; ++i) {
      counts_[(p * nd_ + to_design) * kNumChecks + static_cast<std::size_t>(i)] =
          from.counts_[(p * from.nd_ + from_design) * kNumChecks + static_cast<std::size_t>(i)];
    }
  }
}

std::size_t OutcomeTable::bytes() const {
  std::size_t b = checks_.capacity() + feasible_.capacity() * sizeof(feasible_[0]) +
                  counts_.capacity() * sizeof(Count) + row_set_.capacity();
  for (const auto& f : feasible_) b += f.capacity() * sizeof(f[0]);
  return b;
}

PreparedPart& PreparedPart::operator=(PreparedPart&& o) noexcept {
  spec = std::move(o.spec);
  part = std::move(o.part);
  z_c = o.z_c;
  section = std::move(o.section);
  section_index = SectionIndex(section);  // rebuilt: it points into this part's section
  band = std::move(o.band);
  sweep = std::move(o.sweep);
  load_points = std::move(o.load_points);
  part_key = o.part_key;
  quality = o.quality;
  model = std::move(o.model);
  return *this;
}

PreparedPart& PreparedPart::operator=(const PreparedPart& o) {
  if (this == &o) return *this;
  spec = o.spec;
  part = o.part;
  z_c = o.z_c;
  section = o.section;
  section_index = SectionIndex(section);
  band = o.band;
  sweep = o.sweep;
  load_points = o.load_points;
  part_key = o.part_key;
  quality = o.quality;
  model = o.model;
  return *this;
}

PreparedPart prepare_part(const PartSpec& spec, const Job& job) {
  return prepare_part(spec, load_part(spec.file, spec.load), job);
}

PreparedPart prepare_part(const PartSpec& spec, Part part, const Job& job) {
  PreparedPart p;
  p.spec = spec;
  p.part = std::move(part);
  const double depth = job.grasp_space.depth;
  const double height = p.part.z_top - p.part.bbox_O.min.z();
  p.z_c = p.part.z_top - depth;
  if (!(depth > 0) || !(depth < height)) {
    // A part that is too small in its units may be in other ones (issue 13): say which.
    const std::string hint = likely_unit_hint(p.part, depth);
    throw InputError("grasp_space.depth: " + fmt(depth) + " mm is not inside part '" + spec.name + "', which is " +
                     fmt(height) + " mm tall; the contact plane must cut the part" + (hint.empty() ? "" : "; " + hint));
  }
  // The section, the sweep and the load points each read the part alone and fill their own
  // member: built side by side (issue 16: the last part loaded is on the run's critical path).
  const auto contact_plane = [&] {
    if (p.part.is_point_cloud) {
      p.band = point_band(p.part.cloud_O, p.z_c, job.finger.point_cloud_radius);
    } else {
      p.section = cross_section(p.part.mesh_O, p.z_c);
      p.section_index = SectionIndex(p.section);
    }
  };
  if (job.method == Method::physical) {
    // §11.2: the plates reach from the tips' bottom edge up past the part's top.
    const double z_lo = p.z_c - job.finger.shape.tip_height / 2.0;
    tbb::parallel_invoke(
        contact_plane,
        [&] {
          p.sweep = p.part.is_point_cloud ? SweepIndex(p.part.cloud_O, z_lo, p.part.z_top)
                                          : SweepIndex(p.part.mesh_O, z_lo, p.part.z_top);
        },
        [&] {
          // §11.3: the load point is one of the part's vertices (a cloud's points).
          p.load_points = std::make_shared<const grasp::LoadPointIndex>(
              p.part.is_point_cloud ? std::span<const Vec3>(p.part.cloud_O.points)
                                    : std::span<const Vec3>(p.part.mesh_O.vertices));
        });
  } else {
    contact_plane();
  }
  p.part_key = fnv1a64(spec.name);
  const Vec3 e = p.part.bbox_O.extents();
  p.quality.mu = spec.friction;
  p.quality.bbox = Vec2(e.x(), e.y());
  p.quality.d_f_max = job.finger.effective_d_f_max();
  p.quality.cone_edges = job.baseline.cone_edges;
  p.quality.torque_scale = job.baseline.torque_scale;
  p.model.emplace(p.quality);
  return p;
}

std::vector<Contact> pose_contacts(const PreparedPart& part, const GraspPose& pose, const FingerShape& shape,
                                   const PoseOutcome& o) {
  std::vector<Contact> c(static_cast<std::size_t>(contact_count(shape)));
  auto fill = [&](const auto& lateral) {
    for (std::size_t i = 0; i < c.size(); ++i) {
      c[i].p_O = pose.point_at(lateral[i], part.z_c, o.s[i]);
      c[i].n_O = -part.n_out(o.face[i]);
    }
  };
  if (c.size() == 4) fill(tip_laterals<4>(pose, shape));
  else fill(tip_laterals<3>(pose, shape));
  return c;
}

Vec3 PreparedPart::n_out(std::uint32_t id) const {
  if (part.is_point_cloud) return part.cloud_O.normals[id];
  return face_normal(part.mesh_O, id);
}

namespace {

// The contact set of N line hits.
template <int N>
grasp::ContactSetOf<N> contacts_of(const PreparedPart& part, const Vec3& x_g, const Vec3& y_g,
                                   const std::array<double, N>& lateral, const std::array<LineHit, N>& h) {
  grasp::ContactSetOf<N> c;
  for (std::size_t i = 0; i < static_cast<std::size_t>(N); ++i) {
    c[i].p_O = lateral[i] * y_g + Vec3(0, 0, part.z_c) + h[i].s * x_g;
    c[i].n_O = -h[i].n_out_O;
  }
  return c;
}

// SPEC §11.3's hold LP of N contacts (hold_force's, below).
template <int N>
double hold_force_of(const PreparedPart& part, const Job& job, const Vec3& x_g, const grasp::ContactSetOf<N>& contacts,
                     SearchWorkspace& ws) {
  FF_ASSERT(part.load_points, "the part has its load point candidates (physical)");
  grasp::HoldRequest& req = ws.hold_request;
  req.contacts.resize(N);
  for (std::size_t i = 0; i < static_cast<std::size_t>(N); ++i) {
    req.contacts[i].contact = contacts[i];
    req.contacts[i].finger = i < static_cast<std::size_t>(N - 2) ? 1 : 2;
    req.contacts[i].torsion = 0.0;  // SPEC §11.3: point contacts
  }
  req.x_g = x_g;
  req.mu = part.quality.mu;
  req.cone_edges = job.baseline.cone_edges;
  grasp::LoadPoint lp;
  if constexpr (N == 4) {
    lp = part.load_points->farthest_of_four({contacts[0].p_O, contacts[1].p_O, contacts[2].p_O, contacts[3].p_O});
  } else {
    lp = part.load_points->farthest({contacts[0].p_O, contacts[1].p_O, contacts[2].p_O});
  }
  req.external = grasp::weight_and_load(part.spec.mass_g, job.quality.gravity, job.hold.load, lp.p_O);
  ++ws.lp_solves;
  const grasp::LpStatus st = ws.hold->solve(req, ws.hold_result);
  if (st == grasp::LpStatus::numerical_trouble) ++ws.lp_numerical_trouble;
  return st == grasp::LpStatus::optimal ? ws.hold_result.f_req : std::numeric_limits<double>::infinity();
}

}  // namespace

double hold_force(const PreparedPart& part, const Job& job, const Vec3& x_g, const grasp::ContactSet& contacts,
                  SearchWorkspace& ws) {
  return hold_force_of<3>(part, job, x_g, contacts, ws);
}

double hold_force(const PreparedPart& part, const Job& job, const Vec3& x_g, const grasp::ContactSet4& contacts,
                  SearchWorkspace& ws) {
  return hold_force_of<4>(part, job, x_g, contacts, ws);
}

namespace {

// What SPEC §4's checks 1–4 of a pose take from the job, read once.
struct PoseChecks {
  explicit PoseChecks(const Job& job)
      : tau(job.finger.contact_tolerance),
        half_plate(job.finger.shape.base_length / 2.0),
        open_min(job.gripper.effective_opening_min(job.method)),
        open_max(job.gripper.effective_opening_max(job.method)),
        physical(job.method == Method::physical) {}
  double tau;                             // mm (§5.1)
  double half_plate;                      // mm, half the plate's base_length (§11.2)
  std::optional<double> open_min, open_max;  // mm, the stroke (check 4), when set
  bool physical;                          // §11.2's finger collision in place of check 3
};

// SPEC §4's checks 1–4 of one pose, in order (under physical §11.2's finger collision in place
// of check 3): the first that fails, or Check::feasible when all pass (force closure, check 5,
// is the caller's). The pose's geometry comes from three callables: hits(l), the LineHits of
// the tip line at lateral offset l; strip(lo, hi), the sup of s over the section in the open
// strip (check 3); plate(), the part's SweepExtent in the pose's plate region (§11.2). `h` gets
// the three contacts' hits (CP1, CP2, CP3) and `o` the s, faces, h and finger found on the way.
// With `only_contact`, check 1 alone (Q_r's perturbed poses without §11.4, SPEC §6).
//
// N = 4 (a 2 + 2 finger, issue 17 §1; physical only): finger 1's two lines take their first hits,
// contact feasibility holds for both fingers' pairs, and finger 1's apex is the foremost of its
// two tips, min(s_1a, s_1b) (finger 1 closes along +x_g: the tip that touches first stops it).
template <int N, class Hits, class Strip, class Plate>
Check pose_checks(const PoseChecks& pc, const FingerShape& shape, const std::array<double, N>& lateral,
                  const Hits& hits, const Strip& strip, const Plate& plate, bool only_contact,
                  std::array<LineHit, N>& h, PoseOutcome& o) {
  constexpr std::size_t k2 = N - 2;  // finger 2's first contact
  // Copies, one after the other: a cache behind hits() may rehash between the calls.
  for (std::size_t i = 0; i < k2; ++i) h[i] = hits(lateral[i]).first;
  h[k2] = hits(lateral[k2]).last;
  h[k2 + 1] = hits(lateral[k2 + 1]).last;
  // 1. Contact: all the lines hit the part.
  for (std::size_t i = 0; i < static_cast<std::size_t>(N); ++i) {
    if (!h[i].hit) return Check::no_contact;
  }
  o.n_contacts = static_cast<std::uint8_t>(N);
  for (std::size_t i = 0; i < static_cast<std::size_t>(N); ++i) {
    o.s[i] = h[i].s;
    o.face[i] = h[i].face;
  }
  if (only_contact) return Check::feasible;
  // 2. Contact feasibility (§5.1): both tips of finger 2 touch (and of finger 1, with two).
  if (!(std::abs(h[k2].s - h[k2 + 1].s) <= pc.tau + kLengthSlack)) return Check::contact_feasibility;
  if constexpr (N == 4) {
    if (!(std::abs(h[0].s - h[1].s) <= pc.tau + kLengthSlack)) return Check::contact_feasibility;
  }
  const double s_tips = std::max(h[k2].s, h[k2 + 1].s);
  double a_1 = h[0].s;  // finger 1's apex
  if constexpr (N == 4) a_1 = std::min(h[0].s, h[1].s);
  if (!pc.physical) {
    FF_ASSERT(N == 3, "method paper takes three contacts (Job::validate)");
    // 3. Finger-base collision (§5.2), exact on the section: the open strip between finger 2's tips.
    const std::optional<double> sup = strip(std::min(lateral[1], lateral[2]), std::max(lateral[1], lateral[2]));
    o.h = sup ? *sup - s_tips : 0.0;
    if (!(o.h <= shape.tip_depth + kLengthSlack)) return Check::base_collision;
  } else {
    // 3'. Finger collision over both plates, swept along the closing direction (§11.2).
    const SweepExtent& e = plate();
    const double h_1 = e.any ? a_1 - e.min_s : 0.0;      // u_1 = −x_g, a_1 = −s_1
    const double h_2 = e.any ? e.max_s - s_tips : 0.0;   // u_2 = +x_g, a_2 = max(s_2, s_3)
    o.finger = h_2 > h_1 ? 2 : 1;
    o.h = std::max(h_1, h_2);
    if (!(o.h <= shape.tip_depth + kLengthSlack)) return Check::finger_collision;
  }
  // 4. Gripper stroke (when the job names the opening range; always under physical).
  const double opening = s_tips - a_1;
  if ((pc.open_min && opening < *pc.open_min - kLengthSlack) || (pc.open_max && opening > *pc.open_max + kLengthSlack)) {
    return Check::stroke;
  }
  return Check::feasible;
}

// 5. Force closure (§3.2.2) of N contacts: the LP solved, rank(G) = 6 and d* > 1e-9. `qr`
// holds the measures; the workspace counts the solve (and its numerical trouble).
template <int N>
bool force_closure(const PreparedPart& part, SearchWorkspace& ws, const grasp::ContactSetOf<N>& contacts,
                   grasp::QualityResultOf<N>& qr) {
  grasp::QualityRequestOf<N> req;
  req.contacts = contacts;
  ++ws.lp_solves;
  const grasp::LpStatus st = grasp::evaluate(*part.model, ws.quality, req, qr);
  if (st == grasp::LpStatus::numerical_trouble) ++ws.lp_numerical_trouble;
  return st == grasp::LpStatus::optimal && qr.rank() == 6 && qr.force_closure();
}

}  // namespace

double robustness(const PreparedPart& part, const Job& job, const GraspPose& pose, const FingerShape& shape,
                  SearchWorkspace& ws) {
  return robustness(part, job, pose, shape, ws, job.quality.robustness.effective_contact_check(job.method));
}

namespace {

template <int N>
double robustness_of(const PreparedPart& part, const Job& job, const GraspPose& pose, const FingerShape& shape,
                     SearchWorkspace& ws, bool contact_check) {
  const RobustnessSettings& rs = job.quality.robustness;
  const PoseChecks pc(job);
  const std::uint64_t key = pose_key(job.quality.seed, part.part_key, pose.theta, pose.y_o);
  int successes = 0;
  grasp::QualityResultOf<N> qr;
  std::array<LineHit, N> h;
  for (int j = 0; j < rs.samples; ++j) {
    const PoseDraw d = pose_draw(key, static_cast<std::uint64_t>(j), rs.sigma_theta, rs.sigma_y);
    const GraspPose g{pose.theta + d.d_theta, pose.y_o + d.d_y};
    const std::array<double, N> lateral = tip_laterals<N>(g, shape);
    // Single queries at the perturbed θ, bitwise those of the grid's oriented views.
    auto hits = [&](double l) {
      ++ws.line_queries;
      return part.is_cloud() ? band_hits(part.band, g.theta, l) : part.section_index.hits(g.theta, l);
    };
    auto strip = [&](double lo, double hi) {
      return part.is_cloud() ? band_max_s_in_open_strip(part.band, g.theta, lo, hi)
                             : part.section_index.max_s_in_open_strip(g.theta, lo, hi);
    };
    auto plate = [&] { return sweep_extent(part.sweep, g.theta, g.y_o - pc.half_plate, g.y_o + pc.half_plate); };
    // Without §11.4 only the contacts are taken again (checks 2–4 are skipped, SPEC §6).
    PoseOutcome o;
    if (pose_checks<N>(pc, shape, lateral, hits, strip, plate, !contact_check, h, o) != Check::feasible) continue;
    if (force_closure<N>(part, ws, contacts_of<N>(part, g.x_g(), g.y_g(), lateral, h), qr) &&
        qr.q_fc >= rs.alpha - 1e-9) {
      ++successes;
    }
  }
  return static_cast<double>(successes) / rs.samples;
}

}  // namespace

double robustness(const PreparedPart& part, const Job& job, const GraspPose& pose, const FingerShape& shape,
                  SearchWorkspace& ws, bool contact_check) {
  if (contact_count(shape) == 4) return robustness_of<4>(part, job, pose, shape, ws, contact_check);
  return robustness_of<3>(part, job, pose, shape, ws, contact_check);
}

namespace {

// Checks 1–5, under physical the hold check, and the measures of one pose, on its geometry's
// callables (pose_checks'); `o` gets the outcome. x_g and y_g are the pose's axes.
template <int N, class Hits, class Strip, class Plate>
void evaluate_pose_of(const PreparedPart& part, const Job& job, const PoseChecks& pc, const QualityWeights& w,
                      const GraspPose& pose, const Vec3& x_g, const Vec3& y_g, const FingerShape& shape,
                      const Hits& hits, const Strip& strip, const Plate& plate, SearchWorkspace& ws, PoseOutcome& o) {
  const std::array<double, N> lateral = tip_laterals<N>(pose, shape);
  std::array<LineHit, N> h;
  // Checks 1–4.
  o.check = pose_checks<N>(pc, shape, lateral, hits, strip, plate, false, h, o);
  if (o.check != Check::feasible) return;
  // 5. Force closure (§3.2.2).
  const grasp::ContactSetOf<N> contacts = contacts_of<N>(part, x_g, y_g, lateral, h);
  grasp::QualityResultOf<N>& qr = ws.quality_result_of<N>();
  if (!force_closure<N>(part, ws, contacts, qr)) {
    o.check = Check::force_closure;
    return;
  }
  // 6. Hold (§11.3, physical): the gripper's force holds the part against its weight and the
  // test load.
  if (pc.physical) {
    o.m.f_req = hold_force_of<N>(part, job, x_g, contacts, ws);
    o.m.q_hold = grasp::q_hold(o.m.f_req, job.gripper.force);
    if (!(o.m.f_req <= job.gripper.force * (1 + 1e-9))) {
      o.check = Check::hold;
      return;
    }
  }
  o.check = Check::feasible;
  o.m.q_fc = qr.q_fc;
  o.m.q_com = qr.q_com;
  o.m.q_v = qr.q_v.value_or(0.0);
  o.m.v = qr.v;
  o.m.q_r = robustness_of<N>(part, job, pose, shape, ws, job.quality.robustness.effective_contact_check(job.method));
  o.m.q_net = q_net(w, o.m);
}

// evaluate_pose_of for the shape's three or four contacts.
template <class Hits, class Strip, class Plate>
void evaluate_pose(const PreparedPart& part, const Job& job, const PoseChecks& pc, const QualityWeights& w,
                   const GraspPose& pose, const Vec3& x_g, const Vec3& y_g, const FingerShape& shape, const Hits& hits,
                   const Strip& strip, const Plate& plate, SearchWorkspace& ws, PoseOutcome& o) {
  if (contact_count(shape) == 4) {
    evaluate_pose_of<4>(part, job, pc, w, pose, x_g, y_g, shape, hits, strip, plate, ws, o);
  } else {
    evaluate_pose_of<3>(part, job, pc, w, pose, x_g, y_g, shape, hits, strip, plate, ws, o);
  }
}

// grasp_space.theta_solve (issue 17 §2, docs/design.md "Grasps solved in θ"): the θ nearest
// `theta` in [theta − half, theta + half) where finger 2's two tips touch equally, s_2 = s_3,
// at lateral offset y_o; nullopt when there is none. f(t) = s_2(t) − s_3(t) is sampled at
// kSolveSamples steps on each side (the samples' hits cached per θ task in ws.solve_hits:
// poses and designs share their lines), each sign change is refined by the Illinois method on
// single queries, and a root is taken when |f| ≤ τ there (a jump of f between two faces is
// not). The root is rounded to the micro-radian (the store's key resolution; it moves s_2 − s_3
// by at most d_f·5e-7 mm), so that a flat face's one normal is the same θ for every design and
// y_o. Meshes only: a point cloud's s is piecewise constant.
constexpr int kSolveSamples = 4;

std::optional<double> solve_theta(const PreparedPart& part, const PoseChecks& pc, double theta, double half,
                                  double y_o, const FingerShape& shape, double f_grid, SearchWorkspace& ws) {
  const std::vector<Tip>& f2 = shape.finger_tips(2);
  const double l2 = y_o + f2[0].offset, l3 = y_o + f2[1].offset;
  auto f_at = [&](double t) -> std::optional<double> {
    ws.line_queries += 2;
    const LineHit a = part.section_index.hits(t, l2).last;
    const LineHit b = part.section_index.hits(t, l3).last;
    if (!a.hit || !b.hit) return std::nullopt;
    return a.s - b.s;
  };
  constexpr int n = 2 * kSolveSamples + 1;
  std::array<double, n> t{};
  std::array<std::optional<double>, n> f{};
  for (int j = 0; j < n; ++j) {
    const int k = j - kSolveSamples;
    t[j] = k == 0 ? theta : theta + half * static_cast<double>(k) / kSolveSamples;
    if (k == 0) {
      f[j] = f_grid;
      continue;
    }
    std::unordered_map<double, LineHit>& cache = ws.solve_hits[static_cast<std::size_t>(j)];
    auto query = [&](double l) -> LineHit {
      const auto it = cache.find(l);
      if (it != cache.end()) return it->second;
      ++ws.line_queries;
      return cache.emplace(l, part.section_index.hits(t[j], l).last).first->second;
    };
    const LineHit a = query(l2);
    const LineHit b = query(l3);
    if (a.hit && b.hit) f[j] = a.s - b.s;
  }
  std::optional<double> best;
  for (int j = 0; j + 1 < n; ++j) {
    if (!f[j] || !f[j + 1]) continue;
    double a = t[j], b = t[j + 1], fa = *f[j], fb = *f[j + 1];
    if (fa * fb > 0) continue;
    // Illinois: regula falsi with the retained end's value halved.
    double r = fa == 0 ? a : b;
    double fr = fa == 0 ? fa : fb;
    int side = 0;
    for (int it = 0; it < 100 && fa != 0 && fb != 0; ++it) {
      r = (a * fb - b * fa) / (fb - fa);
      if (!(r > std::min(a, b) && r < std::max(a, b))) r = 0.5 * (a + b);
      const std::optional<double> v = f_at(r);
      if (!v) break;
      fr = *v;
      if (std::abs(fr) <= 1e-9 || std::abs(b - a) <= 1e-10) break;
      if (fr * fb < 0) {
        a = b;
        fa = fb;
        b = r;
        fb = fr;
        side = 0;
      } else {
        b = r;
        fb = fr;
        if (side == 1) fa *= 0.5;
        side = 1;
      }
    }
    if (!(std::abs(fr) <= pc.tau)) continue;  // a jump between faces, not a touch
    r = static_cast<double>(quantize6(r)) * 1e-6;
    if (!(r >= theta - half && r < theta + half)) continue;
    if (!best || std::abs(r - theta) < std::abs(*best - theta) ||
        (std::abs(r - theta) == std::abs(*best - theta) && r < *best)) {
      best = r;
    }
  }
  return best;
}

// The checks and measures of every pose of one θ, on a mesh section or a point band.
// With `memo` (ThetaMemo), its sweep and plate extents are used and kept, and ws's maps (the
// memo's, swapped in by the caller) are not cleared.
template <class Oriented>
void evaluate_oriented(const PreparedPart& part, const Job& job, const std::vector<FingerShape>& shapes,
                       const PoseGrid& grid, std::size_t ti, SearchWorkspace& ws,
                       std::vector<std::vector<PoseOutcome>>& out, const Oriented& os, ThetaMemo* memo = nullptr) {
  const double theta = grid.theta[ti];
  const Vec3 x_g = os.x_g(), y_g = os.y_g();
  const QualityWeights w = job.quality.weights.effective(job.method);
  const PoseChecks pc(job);
  // §11.2: the plate's region depends on (θ, y_o) only, so one extent serves every design.
  std::optional<OrientedSweep> sweep_here;
  std::vector<std::optional<SweepExtent>> plate_here;
  std::optional<OrientedSweep>& sweep = memo ? memo->sweep : sweep_here;
  std::vector<std::optional<SweepExtent>>& plate = memo ? memo->plate : plate_here;
  if (plate.size() != (pc.physical ? grid.y_o.size() : 0)) plate.assign(pc.physical ? grid.y_o.size() : 0, std::nullopt);
  std::unordered_map<double, LineHits>& cache = ws.line_hits;  // this θ's: cleared, its buckets kept
  if (!memo) {
    cache.clear();
    cache.reserve(grid.y_o.size() * 3 * shapes.size());
  }
  auto hits = [&](double l) -> const LineHits& {
    auto it = cache.find(l);
    if (it != cache.end()) return it->second;
    ++ws.line_queries;
    return cache.emplace(l, os.hits(l)).first->second;
  };
  auto strip = [&](double lo, double hi) { return os.max_s_in_open_strip(lo, hi); };
  const bool solve = job.grasp_space.effective_theta_solve(job.method) && !part.is_cloud();
  const double half = job.grasp_space.theta.step / 2.0;
  ws.solve_hits.resize(2 * kSolveSamples + 1);
  if (!memo) {
    for (auto& m : ws.solve_hits) m.clear();
    ws.solved_hits.clear();
    ws.solved_plates.clear();
  }
  out.resize(shapes.size());
  for (std::size_t di = 0; di < shapes.size(); ++di) {
    const FingerShape& shape = shapes[di];
    out[di].assign(grid.y_o.size(), PoseOutcome{});
    for (std::size_t yi = 0; yi < grid.y_o.size(); ++yi) {
      const double y = grid.y_o[yi];
      PoseOutcome& o = out[di][yi];
      auto plate_of = [&]() -> const SweepExtent& {
        if (!sweep) sweep.emplace(part.sweep, theta);
        if (!plate[yi]) plate[yi] = sweep->extent(y - pc.half_plate, y + pc.half_plate);
        return *plate[yi];
      };
      evaluate_pose(part, job, pc, w, GraspPose{theta, y}, x_g, y_g, shape, hits, strip, plate_of, ws, o);
      if (!solve || o.check != Check::contact_feasibility) continue;
      // §2 of issue 17: the nearest θ where finger 2's tips touch equally, evaluated instead.
      ++ws.theta_solve_tries;
      const std::size_t k2 = o.n_contacts - 2u;  // finger 2's pair
      const std::optional<double> t = solve_theta(part, pc, theta, half, y, shape, o.s[k2] - o.s[k2 + 1], ws);
      if (!t) continue;
      ++ws.theta_solved;
      const GraspPose g{*t, y};
      const std::int64_t tq = quantize6(*t);
      auto hits_t = [&](double l) -> LineHits {
        const auto it = ws.solved_hits.find({tq, l});
        if (it != ws.solved_hits.end()) return it->second;
        ++ws.line_queries;
        return ws.solved_hits.emplace(SearchWorkspace::SolvedKey{tq, l}, part.section_index.hits(g.theta, l))
            .first->second;
      };
      auto strip_t = [&](double lo, double hi) { return part.section_index.max_s_in_open_strip(g.theta, lo, hi); };
      auto plate_t = [&]() -> SweepExtent {
        const SearchWorkspace::SolvedKey key{tq, static_cast<double>(yi)};
        const auto it = ws.solved_plates.find(key);
        if (it != ws.solved_plates.end()) return it->second;
        return ws.solved_plates.emplace(key, sweep_extent(part.sweep, g.theta, y - pc.half_plate, y + pc.half_plate))
            .first->second;
      };
      o = PoseOutcome{};
      o.solved_theta = *t;
      evaluate_pose(part, job, pc, w, g, g.x_g(), g.y_g(), shape, hits_t, strip_t, plate_t, ws, o);
    }
  }
}

}  // namespace

void evaluate_theta(const PreparedPart& part, const Job& job, const std::vector<FingerShape>& shapes,
                    const PoseGrid& grid, std::size_t ti, SearchWorkspace& ws,
                    std::vector<std::vector<PoseOutcome>>& out, ThetaMemo* memo) {
  if (memo && !part.is_cloud()) {
    if (memo->line_hits.size() > kThetaMemoLimit || memo->solved_hits.size() > kThetaMemoLimit) *memo = ThetaMemo{};
    if (!memo->section) memo->section.emplace(part.section, grid.theta[ti]);
    // The memo's maps stand in for the workspace's for this task (swapped back however it ends).
    struct Swap {
      SearchWorkspace& ws;
      ThetaMemo& m;
      void swap_all() {
        std::swap(ws.line_hits, m.line_hits);
        std::swap(ws.solve_hits, m.solve_hits);
        std::swap(ws.solved_hits, m.solved_hits);
        std::swap(ws.solved_plates, m.solved_plates);
      }
      Swap(SearchWorkspace& w, ThetaMemo& t) : ws(w), m(t) { swap_all(); }
      ~Swap() { swap_all(); }
      Swap(const Swap&) = delete;
      Swap& operator=(const Swap&) = delete;
    } swap(ws, *memo);
    evaluate_oriented(part, job, shapes, grid, ti, ws, out, *memo->section, memo);
    return;
  }
  if (part.is_cloud()) {
    evaluate_oriented(part, job, shapes, grid, ti, ws, out, OrientedBand(part.band, grid.theta[ti]));
  } else {
    evaluate_oriented(part, job, shapes, grid, ti, ws, out, OrientedSection(part.section, grid.theta[ti]));
  }
}

void evaluate_theta(const PreparedPart& part, const Job& job, const PoseGrid& grid, std::size_t ti,
                    SearchWorkspace& ws, std::vector<std::vector<PoseOutcome>>& out) {
  evaluate_theta(part, job, design_shapes(job.finger, design_space(job.finger)), grid, ti, ws, out);
}

std::vector<FingerShape> design_shapes(const FingerSettings& finger, const std::vector<Design>& designs) {
  std::vector<FingerShape> shapes;
  shapes.reserve(designs.size());
  for (const Design& d : designs) shapes.push_back(finger_shape(finger, d));
  return shapes;
}

bool ranks_above(const Measures& a, const GraspPose& pa, const Measures& b, const GraspPose& pb) {
  if (round9(a.q_net) != round9(b.q_net)) return round9(a.q_net) > round9(b.q_net);
  if (round9(a.q_fc) != round9(b.q_fc)) return round9(a.q_fc) > round9(b.q_fc);
  return precedes(pa, pb);
}

namespace {

// The worst: lowest Q_net, then lower Q_fc, then the same position rules as the best.
bool ranks_below(const Measures& a, const GraspPose& pa, const Measures& b, const GraspPose& pb) {
  if (round9(a.q_net) != round9(b.q_net)) return round9(a.q_net) < round9(b.q_net);
  if (round9(a.q_fc) != round9(b.q_fc)) return round9(a.q_fc) < round9(b.q_fc);
  return precedes(pa, pb);
}

// ε ranking (SPEC §8): ε rounded to 9 decimals, then the pose order.
bool eps_above(double ea, const GraspPose& pa, double eb, const GraspPose& pb) {
  if (round9(ea) != round9(eb)) return round9(ea) > round9(eb);
  return precedes(pa, pb);
}

template <int N>
double epsilon_of_n(const PreparedPart& part, const std::vector<Contact>& contacts, grasp::QualityWorkspace& ws) {
  grasp::QualityRequestOf<N> req;
  for (std::size_t i = 0; i < static_cast<std::size_t>(N); ++i) req.contacts[i] = contacts[i];
  req.with_epsilon = true;
  grasp::QualityResultOf<N> qr;
  (void)grasp::evaluate(*part.model, ws, req, qr);
  return qr.epsilon ? qr.epsilon->epsilon : 0.0;
}

// ε (SPEC §8) of a pose's three or four contacts.
double epsilon_of(const PreparedPart& part, const std::vector<Contact>& contacts, grasp::QualityWorkspace& ws) {
  return contacts.size() == 4 ? epsilon_of_n<4>(part, contacts, ws) : epsilon_of_n<3>(part, contacts, ws);
}

// Why a part is ruled out, in words: its decisive check (core decisive_check).
std::string decisive_rejection(const PartDesignSummary& s, Method method, std::size_t poses) {
  const std::vector<Check> order = method_checks(method);
  const std::size_t last = decisive_check(order, s.rejected);
  const std::size_t n = at(s.rejected, order[last]);
  std::string t = std::string(check_name(order[last])) + " rejects ";
  t += n == 1 ? std::string("the 1 pose") : "all " + std::to_string(n) + " poses";
  if (last > 0) {
    t += n == 1 ? " that passes" : " that pass";
    t += last == 1 ? " " + std::string(check_name(order[0])) : " the checks before it";
    t += " (of " + std::to_string(poses) + ")";
  } else if (n != poses) {
    t += " (of " + std::to_string(poses) + ")";
  }
  return t;
}

std::string join_parts(const std::vector<std::string>& v) {
  std::string s;
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? "; " : "") + v[i];
  return s;
}

// Per design: each part's rejections, best and worst grasp, and the fingertip score FS.
}  // namespace

void summarize_designs(const std::vector<PreparedPart>& parts, const Job& job, SearchResult& r) {
  const PoseGrid& g = r.grid;
  r.summaries.assign(r.designs.size(), DesignSummary{});
  for (std::size_t di = 0; di < r.designs.size(); ++di) {
    DesignSummary& ds = r.summaries[di];
    ds.design = r.designs[di];
    ds.parts.resize(parts.size());
    std::vector<std::string> why;
    bool all = true;
    double sum = 0.0;
    for (std::size_t pi = 0; pi < parts.size(); ++pi) {
      PartDesignSummary& s = ds.parts[pi];
      const std::size_t n = r.outcomes.poses();
      s.rejected = r.outcomes.rejected(pi, di);
      Measures best_m, worst_m;
      GraspPose best_p, worst_p;
      r.outcomes.for_each_feasible(pi, di, [&](std::size_t k, const PoseOutcome& o) {
        ++s.feasible;
        const GraspPose p = pose_of(g, k, o);
        if (!s.best || ranks_above(o.m, p, best_m, best_p)) {
          s.best = k;
          best_m = o.m;
          best_p = p;
        }
        if (!s.worst || ranks_below(o.m, p, worst_m, worst_p)) {
          s.worst = k;
          worst_m = o.m;
          worst_p = p;
        }
      });
      if (s.best) {
        sum += best_m.q_net;
      } else {
        all = false;
        why.push_back("part '" + parts[pi].spec.name + "' has no feasible grasp: " +
                      decisive_rejection(s, job.method, n));
      }
    }
    ds.feasible_for_set = all && !parts.empty();
    ds.score = ds.feasible_for_set ? sum / static_cast<double>(parts.size()) : 0.0;
    ds.why_infeasible = join_parts(why);
  }
}

namespace {

// ε of every design's best grasps (Qhull, ~1.4 ms each), in parallel, one slot each.
void best_epsilons(const std::vector<PreparedPart>& parts, const Job& job, SearchResult& r, grasp::LpBackend lp,
                   EpsilonCache* cache) {
  const PoseGrid& g = r.grid;
  std::vector<std::pair<std::size_t, std::size_t>> jobs;  // (design, part)
  for (std::size_t di = 0; di < r.summaries.size(); ++di) {
    for (std::size_t pi = 0; pi < parts.size(); ++pi) {
      if (r.summaries[di].parts[pi].best) jobs.emplace_back(di, pi);
    }
  }
  const std::vector<FingerShape> shapes = design_shapes(job.finger, r.designs);
  tbb::enumerable_thread_specific<grasp::QualityWorkspace> tws([lp] { return grasp::QualityWorkspace(lp); });
  std::vector<char> fresh(jobs.size(), 0);
  tbb::parallel_for(std::size_t{0}, jobs.size(), [&](std::size_t i) {
    const auto [di, pi] = jobs[i];
    PartDesignSummary& s = r.summaries[di].parts[pi];
    const std::size_t k = *s.best;
    if (const double* known = cache ? cache->find({pi, di, k}) : nullptr) {
      s.best_epsilon = *known;
      return;
    }
    const PoseOutcome o = r.outcomes.at(pi, di, k);
    s.best_epsilon = epsilon_of(parts[pi], pose_contacts(parts[pi], pose_of(g, k, o), shapes[di], o), tws.local());
    fresh[i] = 1;
  });
  if (cache) {
    for (std::size_t i = 0; i < jobs.size(); ++i) {
      if (!fresh[i]) continue;
      const auto [di, pi] = jobs[i];
      const PartDesignSummary& s = r.summaries[di].parts[pi];
      cache->add({pi, di, *s.best}, *s.best_epsilon);
    }
  }
}

// Both Q_r variants of every design's best and worst grasps (QrVariants): the job's is the
// stored one, the other is computed here, in parallel, one slot each.
void reported_q_r_variants(const std::vector<PreparedPart>& parts, const Job& job, SearchResult& r,
                           grasp::LpBackend lp) {
  const PoseGrid& g = r.grid;
  const bool used = job.quality.robustness.effective_contact_check(job.method);
  struct Slot {
    std::size_t di, pi, pose;
    std::optional<QrVariants>* out;
  };
  std::vector<Slot> slots;
  for (std::size_t di = 0; di < r.summaries.size(); ++di) {
    for (std::size_t pi = 0; pi < parts.size(); ++pi) {
      PartDesignSummary& s = r.summaries[di].parts[pi];
      if (s.best) slots.push_back({di, pi, *s.best, &s.best_q_r});
      if (s.worst) slots.push_back({di, pi, *s.worst, &s.worst_q_r});
    }
  }
  const std::vector<FingerShape> shapes = design_shapes(job.finger, r.designs);
  tbb::enumerable_thread_specific<SearchWorkspace> tws([lp] { return SearchWorkspace(lp); });
  tbb::parallel_for(std::size_t{0}, slots.size(), [&](std::size_t i) {
    const Slot& sl = slots[i];
    const PoseOutcome o = r.outcomes.at(sl.pi, sl.di, sl.pose);
    const double stored = o.m.q_r;
    const double other = robustness(parts[sl.pi], job, pose_of(g, sl.pose, o), shapes[sl.di], tws.local(), !used);
    *sl.out = used ? QrVariants{other, stored} : QrVariants{stored, other};
  });
}

// The chosen design: max FS rounded to 9 decimals; ties to the smaller d_f (SPEC §7), over the
// design vector design_precedes().
void choose_design(const Job& job, SearchResult& r) {
  r.chosen.reset();
  for (std::size_t di = 0; di < r.summaries.size(); ++di) {
    const DesignSummary& ds = r.summaries[di];
    if (!ds.feasible_for_set) continue;
    if (!r.chosen) {
      r.chosen = di;
      continue;
    }
    const DesignSummary& c = r.summaries[*r.chosen];
    if (round9(ds.score) > round9(c.score) || (round9(ds.score) == round9(c.score) && design_precedes(ds.design, c.design))) {
      r.chosen = di;
    }
  }
  r.why_none.clear();
  if (!r.chosen) {
    std::vector<std::string> why;
    for (const DesignSummary& ds : r.summaries) {
      why.push_back(design_label(ds.design, job.finger) + ": " + ds.why_infeasible);
    }
    r.why_none = "no design is feasible for every part: " + join_parts(why);
  }
}

// Table 13's comparison on the chosen design.
void compare_chosen(const std::vector<PreparedPart>& parts, const Job& job, SearchResult& r, grasp::LpBackend lp,
                    EpsilonCache* cache) {
  r.comparison = Comparison{};
  if (!r.chosen) return;
  const PoseGrid& g = r.grid;
  const std::size_t dc = *r.chosen;
  const FingerShape shape = finger_shape(job.finger, r.designs[dc]);
  double sum_q = 0, sum_e = 0;
  std::size_t n_q = 0, n_e = 0;
  for (std::size_t pi = 0; pi < parts.size(); ++pi) {
    // The chosen design's feasible grasps of this part (index i into these vectors).
    std::vector<std::size_t> pose;
    std::vector<PoseOutcome> outs;
    r.outcomes.for_each_feasible(pi, dc, [&](std::size_t k, const PoseOutcome& o) {
      pose.push_back(k);
      outs.push_back(o);
    });
    std::vector<double> eps(outs.size(), 0.0);
    // ε for every feasible grasp of the chosen design, in parallel (deterministic per slot);
    // the best grasp's is known already.
    const PartDesignSummary& cs = r.summaries[dc].parts[pi];
    tbb::enumerable_thread_specific<grasp::QualityWorkspace> tws([lp] { return grasp::QualityWorkspace(lp); });
    std::vector<char> fresh(outs.size(), 0);
    tbb::parallel_for(std::size_t{0}, outs.size(), [&](std::size_t i) {
      const std::size_t k = pose[i];
      if (cs.best && k == *cs.best && cs.best_epsilon) {
        eps[i] = *cs.best_epsilon;
        return;
      }
      if (const double* known = cache ? cache->find({pi, dc, k}) : nullptr) {
        eps[i] = *known;
        return;
      }
      eps[i] = epsilon_of(parts[pi], pose_contacts(parts[pi], pose_of(g, k, outs[i]), shape, outs[i]), tws.local());
      fresh[i] = 1;
    });
    if (cache) {
      for (std::size_t i = 0; i < outs.size(); ++i) {
        if (fresh[i]) cache->add({pi, dc, pose[i]}, eps[i]);
      }
    }
    std::vector<std::size_t> by_q(outs.size());
    std::iota(by_q.begin(), by_q.end(), std::size_t{0});
    auto by_e = by_q;
    std::sort(by_q.begin(), by_q.end(), [&](std::size_t a, std::size_t b) {
      return ranks_above(outs[a].m, pose_of(g, pose[a], outs[a]), outs[b].m, pose_of(g, pose[b], outs[b]));
    });
    std::sort(by_e.begin(), by_e.end(), [&](std::size_t a, std::size_t b) {
      return eps_above(eps[a], pose_of(g, pose[a], outs[a]), eps[b], pose_of(g, pose[b], outs[b]));
    });
    PartComparison pc;
    auto row = [&](std::size_t i) {
      const std::size_t k = pose[i];
      return RankedGrasp{k, outs[i].theta_at(g.theta_of(k)), g.y_o_of(k), outs[i].m.q_net, eps[i],
                         grasp::weight_moment(parts[pi].spec.mass_g, g.y_o_of(k), job.quality.gravity)};
    };
    for (std::size_t i = 0; i < std::min<std::size_t>(3, by_q.size()); ++i) {
      pc.by_q_net.push_back(row(by_q[i]));
      sum_q += pc.by_q_net.back().m_g;
      ++n_q;
    }
    for (std::size_t i = 0; i < std::min<std::size_t>(3, by_e.size()); ++i) {
      pc.by_epsilon.push_back(row(by_e[i]));
      sum_e += pc.by_epsilon.back().m_g;
      ++n_e;
    }
    r.comparison.parts.push_back(std::move(pc));
  }
  r.comparison.mean_m_g_q_net = n_q ? sum_q / static_cast<double>(n_q) : 0.0;
  r.comparison.mean_m_g_epsilon = n_e ? sum_e / static_cast<double>(n_e) : 0.0;
}

}  // namespace

void summarize(const std::vector<PreparedPart>& parts, const Job& job, SearchResult& r, grasp::LpBackend lp,
               EpsilonCache* cache) {
  summarize_designs(parts, job, r);
  best_epsilons(parts, job, r, lp, cache);
  reported_q_r_variants(parts, job, r, lp);
  choose_design(job, r);
  compare_chosen(parts, job, r, lp, cache);
}

void set_chosen(const std::vector<PreparedPart>& parts, const Job& job, SearchResult& r, std::size_t design,
                grasp::LpBackend lp, EpsilonCache* cache) {
  r.chosen = design;
  r.why_none.clear();
  compare_chosen(parts, job, r, lp, cache);
}

struct SearchLoop::Workspaces {
  explicit Workspaces(grasp::LpBackend lp) : tls([lp] { return SearchWorkspace(lp); }) {}
  tbb::enumerable_thread_specific<SearchWorkspace> tls;
};

SearchLoop::SearchLoop(const std::vector<PreparedPart>& parts, const Job& job, grasp::LpBackend lp, SearchResult& r,
                       const std::vector<Design>* designs, bool pose_checks)
    : parts_(parts), job_(job), r_(r), ws_(std::make_unique<Workspaces>(lp)) {
  r.grid = make_grid(job.grasp_space);
  r.designs = designs ? *designs : design_space(job.finger);
  shapes_ = design_shapes(job.finger, r.designs);
  r.outcomes = OutcomeTable(parts.size(), r.designs.size(), r.grid.theta.size(), r.grid.y_o.size(), pose_checks);
}

SearchLoop::~SearchLoop() = default;

void SearchLoop::run(const std::vector<SearchTask>& tasks, const Sink& sink) {
  const std::size_t nd = r_.designs.size();
  if (executor_ != nullptr) {
    executor_->evaluate(tasks, r_.designs, [&](std::size_t k, std::vector<std::vector<PoseOutcome>>& slab,
                                               const SearchStats& counts) {
      const SearchTask t = tasks[k];
      for (std::size_t di = 0; di < nd; ++di) r_.outcomes.set_row(t.part, di, t.theta, slab[di].data());
      remote_counts_.lp_solves += counts.lp_solves;
      remote_counts_.line_queries += counts.line_queries;
      remote_counts_.lp_numerical_trouble += counts.lp_numerical_trouble;
      remote_counts_.theta_solve_tries += counts.theta_solve_tries;
      remote_counts_.theta_solved += counts.theta_solved;
      if (sink) sink(k, slab);
    });
    return;
  }
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, tasks.size(), 1), [&](const tbb::blocked_range<std::size_t>& br) {
    SearchWorkspace& ws = ws_->tls.local();
    for (std::size_t k = br.begin(); k != br.end(); ++k) {
      const SearchTask t = tasks[k];
      ThetaMemo* memo = memos_ ? &(*memos_)[t.part * r_.grid.theta.size() + t.theta] : nullptr;
      evaluate_theta(parts_[t.part], job_, shapes_, r_.grid, t.theta, ws, ws.slab, memo);
      for (std::size_t di = 0; di < nd; ++di) r_.outcomes.set_row(t.part, di, t.theta, ws.slab[di].data());
      if (sink) sink(k, ws.slab);
    }
  });
}

void SearchLoop::add_counts(SearchStats& stats) const {
  stats.lp_solves += remote_counts_.lp_solves;
  stats.line_queries += remote_counts_.line_queries;
  stats.lp_numerical_trouble += remote_counts_.lp_numerical_trouble;
  stats.theta_solve_tries += remote_counts_.theta_solve_tries;
  stats.theta_solved += remote_counts_.theta_solved;
  for (const SearchWorkspace& ws : ws_->tls) {
    stats.lp_solves += ws.lp_solves;
    stats.line_queries += ws.line_queries;
    stats.lp_numerical_trouble += ws.lp_numerical_trouble;
    stats.theta_solve_tries += ws.theta_solve_tries;
    stats.theta_solved += ws.theta_solved;
  }
}

SearchResult run_search(const std::vector<PreparedPart>& parts, const Job& job, const SearchOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  SearchResult r;
  SearchLoop loop(parts, job, options.lp, r);
  const std::size_t nt = r.grid.theta.size();
  std::vector<SearchTask> tasks;
  tasks.reserve(parts.size() * nt);
  for (std::size_t pi = 0; pi < parts.size(); ++pi) {
    for (std::size_t ti = 0; ti < nt; ++ti) tasks.push_back({pi, ti});
  }
  std::atomic<std::size_t> done{0};
  tbb::task_arena arena(options.threads > 0 ? options.threads : tbb::task_arena::automatic);
  arena.execute([&] {
    loop.run(tasks, [&](std::size_t, const std::vector<std::vector<PoseOutcome>>&) {
      const std::size_t n = ++done;
      if (options.progress) options.progress(n, tasks.size());
    });
    summarize(parts, job, r, options.lp);
  });
  loop.add_counts(r.stats);
  r.stats.poses = static_cast<std::uint64_t>(parts.size() * r.designs.size() * r.outcomes.poses());
  r.stats.search_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

}  // namespace fingerforge
