// Trials after the paper's §6.6 (docs/validation.md "Trials").
#include "fingerforge/sim/trial.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <limits>
#include <optional>

#include "fingerforge/contact/section.hpp"
#include "fingerforge/core/error.hpp"
#include "model_impl.hpp"

namespace fingerforge::sim {

namespace {

constexpr double kM = 1e-3;  // m per mm
constexpr double kInf = std::numeric_limits<double>::infinity();

void require(bool ok, const std::string& field, const std::string& what) {
  if (!ok) throw InputError(field + ": " + what);
}

// Smallest and largest s = v·x_g over the band's pieces where the lateral offset v·y_g lies
// in [lo, hi] (each convex polygon clipped to the strip).
void strip_extent(const Decomposition& band, const Vec2& xg, const Vec2& yg, double lo, double hi, double& s_min,
                  double& s_max) {
  s_min = kInf;
  s_max = -kInf;
  auto take = [&](const Vec2& p) {
    const double s = p.dot(xg);
    s_min = std::min(s_min, s);
    s_max = std::max(s_max, s);
  };
  for (const ConvexPrism& pr : band.prisms) {
    const Polygon2& poly = pr.polygon;
    for (std::size_t i = 0, n = poly.size(); i < n; ++i) {
      const Vec2& a = poly[i];
      const Vec2& b = poly[(i + 1) % n];
      const double la = a.dot(yg), lb = b.dot(yg);
      if (la >= lo && la <= hi) take(a);
      for (double edge : {lo, hi}) {
        if ((la - edge) * (lb - edge) < 0) take(a + (b - a) * ((edge - la) / (lb - la)));
      }
    }
  }
}

// Bang-bang profile: position fraction at time fraction u (peak acceleration 4/T²).
double bang_bang(double u) {
  u = std::clamp(u, 0.0, 1.0);
  return u < 0.5 ? 2 * u * u : 1 - 2 * (1 - u) * (1 - u);
}
double move_time(double distance_mm, double accel) { return 2 * std::sqrt(distance_mm * kM / accel); }

enum class Fingers { open, closed };
enum class Window { none, cycle, load };

struct Phase {
  std::string name;
  double duration = 0;   // s
  Vec3 from = Vec3::Zero(), to = Vec3::Zero();  // hand position in W (m)
  Fingers fingers = Fingers::open;
  bool load = false;
  Window window = Window::none;
  int cycle = -1;
  bool reference_at_end = false;  // the grip has settled: the drift is measured from here
};

Mat3 mat_of(const mjtNum* m9) {
  Mat3 r;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) r(i, j) = m9[3 * i + j];
  return r;
}

double rotation_angle_deg(const Mat3& r) {
  const Vec3 v(r(2, 1) - r(1, 2), r(0, 2) - r(2, 0), r(1, 0) - r(0, 1));
  return std::atan2(0.5 * v.norm(), 0.5 * (r.trace() - 1)) * 180.0 / M_PI;
}

}  // namespace

void TrialSettings::validate(const std::string& field) const {
  struct Bound {
    double value;
    const char* key;
    const char* unit;
    bool zero_allowed;
  };
  require(cycles >= 0, field + ".cycles", "expected ≥ 0, found " + std::to_string(cycles));
  for (const Bound& b : {Bound{lift, "lift", "mm", false}, Bound{carry, "carry", "mm", true},
                         Bound{max_acceleration, "max_acceleration", "m/s²", false},
                         Bound{approach_height, "approach_height", "mm", false}, Bound{clearance, "clearance", "mm", false},
                         Bound{settle_time, "settle_time", "s", false}, Bound{release_time, "release_time", "s", false},
                         Bound{load, "load", "N", true}, Bound{load_time, "load_time", "s", true},
                         Bound{load_ramp, "load_ramp", "s", true}, Bound{slip_limit, "slip_limit", "mm", false},
                         Bound{rotation_limit, "rotation_limit", "degrees", false}}) {
    const bool ok = std::isfinite(b.value) && (b.zero_allowed ? b.value >= 0 : b.value > 0);
    require(ok, field + "." + b.key,
            std::string(b.zero_allowed ? "expected a value ≥ 0 (" : "expected a value > 0 (") + b.unit + "), found " +
                std::to_string(b.value));
  }
  require(std::isfinite(lost_factor) && lost_factor >= 1, field + ".lost_factor",
          "expected ≥ 1, found " + std::to_string(lost_factor));
  require(std::isfinite(rest_window) && rest_window > 0 && rest_window <= load_time, field + ".rest_window",
          "expected a time > 0 and at most load_time (" + std::to_string(load_time) + " s), found " +
              std::to_string(rest_window));
  require(std::isfinite(settle_factor) && settle_factor >= 1, field + ".settle_factor",
          "expected ≥ 1, found " + std::to_string(settle_factor));
  require(std::isfinite(rest_slip) && rest_slip >= 0, field + ".rest_slip",
          "expected a value ≥ 0 (mm), found " + std::to_string(rest_slip));
  require(std::isfinite(rest_rotation) && rest_rotation >= 0, field + ".rest_rotation",
          "expected a value ≥ 0 (degrees), found " + std::to_string(rest_rotation));
}

Jaw jaw_of(const SimModel& model, const GraspPose& pose, double clearance) {
  const SimPart& part = model.part();
  const FingerShape& f = model.fingers();
  const Vec2 xg = pose.x_g().head<2>(), yg = pose.y_g().head<2>();
  // The tip lines of the shape's list: finger 1 closes along +x_g (first hit), finger 2 along −x_g (last).
  const std::vector<Tip>& tips1 = f.finger_tips(1);
  const std::vector<Tip>& tips2 = f.finger_tips(2);
  require((tips1.size() == 1 || tips1.size() == 2) && tips2.size() == 2, "sim: finger",
          "the jaw takes one or two tips on finger 1 and two on finger 2, found " + std::to_string(tips1.size()) +
              " and " + std::to_string(tips2.size()));
  Jaw jaw;
  // Finger 1's apex is its foremost tip, the one that touches first (two tips: a 2 + 2 finger).
  bool hit1 = true;
  double s1 = kInf;
  for (const Tip& t : tips1) {
    const LineHits h = section_hits(part.section, pose.theta, pose.lateral(t));
    hit1 = hit1 && h.first.hit;
    if (h.first.hit) s1 = std::min(s1, h.first.s);
  }
  const LineHits h2 = section_hits(part.section, pose.theta, pose.lateral(tips2[0]));
  const LineHits h3 = section_hits(part.section, pose.theta, pose.lateral(tips2[1]));
  jaw.contacts = hit1 && h2.last.hit && h3.last.hit;
  if (hit1) jaw.s1 = s1;
  if (h2.last.hit) jaw.s2 = h2.last.s;
  if (h3.last.hit) jaw.s3 = h3.last.s;
  const double half = f.base_length / 2 + clearance;
  double lo = kInf, hi = -kInf;
  strip_extent(part.collision, xg, yg, pose.y_o - half, pose.y_o + half, lo, hi);
  if (!(lo <= hi)) {
    // The fingers' footprint misses the band: centre on the whole band.
    strip_extent(part.collision, xg, yg, -kInf, kInf, lo, hi);
  }
  if (jaw.contacts) {
    jaw.centre = 0.5 * (jaw.s1 + std::max(jaw.s2, jaw.s3));
    lo = std::min(lo, jaw.s1);
    hi = std::max(hi, std::max(jaw.s2, jaw.s3));
  } else {
    jaw.centre = 0.5 * (lo + hi);
  }
  // Open symmetrically about the jaw's centre, as the Franka Hand's coupled fingers do: both
  // tips then reach their contacts at the same moment. (Opened to the band's extent on each
  // side instead, one finger arrived first and pushed the part across the table until the other
  // came: 0.96 mm for a box with a 2 mm bump between finger 2's tips, tests/sim/trial_test.cpp.)
  const double open = std::max(jaw.centre - lo, hi - jaw.centre) + clearance;
  jaw.open1 = jaw.centre - open;
  jaw.open2 = jaw.centre + open;
  return jaw;
}

LoadPoint farthest_point(const TriangleMesh& mesh_O, const std::array<Vec3, 3>& tri) {
  return grasp::farthest_point(mesh_O.vertices, tri);
}

LoadPoint farthest_point(const TriangleMesh& mesh_O, std::span<const Contact> c) {
  FF_ASSERT(c.size() == 3 || c.size() == 4, "a grasp has three or four contacts");
  if (c.size() == 4) return grasp::farthest_point_of_four(mesh_O.vertices, {c[0].p_O, c[1].p_O, c[2].p_O, c[3].p_O});
  return grasp::farthest_point(mesh_O.vertices, {c[0].p_O, c[1].p_O, c[2].p_O});
}

namespace {

// What a trial does before it steps (mm → m): the hand's pose over the grasp, the finger servo
// targets, and the schedule of phases.
struct Plan {
  Vec3 xg = Vec3::Zero();                  // the pose's x_g in O
  std::array<double, 4> quat{};            // the hand's orientation in W: θ about z
  std::array<double, 2> q_open{}, q_closed{};  // finger servo targets (m)
  std::vector<Phase> phases;
  Vec3 end_W = Vec3::Zero();               // where the last phase leaves the hand
};

// The schedule: approach, `cycles` pick-and-place cycles, then the load sequence.
void schedule(const TrialSettings& ts, double close_time, Plan& plan) {
  std::vector<Phase>& phases = plan.phases;
  Vec3& at = plan.end_W;
  auto move = [&](const std::string& name, const Vec3& delta_mm, Fingers fingers, Window w, int cycle) {
    Phase p;
    p.name = name;
    p.duration = move_time(delta_mm.norm(), ts.max_acceleration);
    p.from = at;
    p.to = at + delta_mm * kM;
    p.fingers = fingers;
    p.window = w;
    p.cycle = cycle;
    at = p.to;
    if (p.duration > 0) phases.push_back(p);
  };
  auto hold = [&](const std::string& name, double duration, Fingers fingers, Window w, int cycle) {
    Phase p;
    p.name = name;
    p.duration = duration;
    p.from = p.to = at;
    p.fingers = fingers;
    p.window = w;
    p.cycle = cycle;
    phases.push_back(p);
    return phases.size() - 1;
  };
  move("approach", Vec3(0, 0, -ts.approach_height), Fingers::open, Window::none, -1);
  for (int k = 0; k < ts.cycles; ++k) {
    const std::string pre = "cycle " + std::to_string(k + 1) + " ";
    phases[hold(pre + "close", close_time, Fingers::closed, Window::none, k)].reference_at_end = true;
    move(pre + "lift", Vec3(0, 0, ts.lift), Fingers::closed, Window::cycle, k);
    move(pre + "carry", Vec3(k % 2 == 0 ? ts.carry : -ts.carry, 0, 0), Fingers::closed, Window::cycle, k);
    move(pre + "place", Vec3(0, 0, -ts.lift), Fingers::closed, Window::cycle, k);
    hold(pre + "release", ts.release_time, Fingers::open, Window::none, k);
  }
  if (ts.load > 0) {
    phases[hold("load close", close_time, Fingers::closed, Window::none, -1)].reference_at_end = true;
    move("load lift", Vec3(0, 0, ts.lift), Fingers::closed, Window::load, -1);
    const std::size_t i = hold("load", ts.load_ramp + ts.load_time, Fingers::closed, Window::load, -1);
    phases[i].load = true;
  }
}

Plan plan_trial(const SimModel& model, const GraspPose& pose, const TrialSettings& ts) {
  const SimPart& part = model.part();
  const Jaw jaw = jaw_of(model, pose, ts.clearance);
  Plan plan;
  // The hand frame H in O, then in W (the part starts at O's axes, lifted onto the table).
  plan.xg = pose.x_g();
  const Vec3 yg = pose.y_g();
  const Vec3 part0_W(0, 0, -part.bbox_O.min.z() * kM);
  const Vec3 grasp_W = part0_W + (pose.y_o * yg + part.z_c * Vec3::UnitZ() + jaw.centre * plan.xg) * kM;
  plan.quat = {std::cos(pose.theta / 2), 0, 0, std::sin(pose.theta / 2)};

  // Finger servo targets: finger 1's apex sits at x_H = q1, finger 2's at x_H = −q2.
  plan.q_open = {(jaw.open1 - jaw.centre) * kM, (jaw.centre - jaw.open2) * kM};
  plan.q_closed = {(jaw.open2 - jaw.centre) * kM, (jaw.centre - jaw.open1) * kM};
  const double close_speed = model.physics().approach_speed();  // m/s
  const double travel = std::max(jaw.contacts ? jaw.s1 - jaw.open1 : jaw.centre - jaw.open1,
                                 jaw.contacts ? jaw.open2 - std::max(jaw.s2, jaw.s3) : jaw.open2 - jaw.centre);
  const double close_time = 1.2 * travel * kM / close_speed + ts.settle_time;
  plan.end_W = grasp_W + Vec3(0, 0, ts.approach_height * kM);
  schedule(ts, close_time, plan);
  return plan;
}

// A box with its own axes (m): centre, axes (columns) and half-extents.
struct OrientedBox {
  Vec3 centre = Vec3::Zero();
  Mat3 axes = Mat3::Identity();
  Vec3 half = Vec3::Zero();
};

// True when a plane separates the two boxes (the separating axis test: the boxes' 3 + 3 face
// normals and their 9 edge cross products); `a` is axis-aligned.
bool separated(const BodyBox& a, const OrientedBox& b) {
  const Vec3 t = b.centre - a.centre;
  auto apart = [&](const Vec3& axis) {
    const double ra = a.half.dot(axis.cwiseAbs());
    const double rb = b.half.dot((b.axes.transpose() * axis).cwiseAbs());
    return std::abs(t.dot(axis)) > ra + rb;
  };
  for (int i = 0; i < 3; ++i) {
    if (apart(Vec3::Unit(i)) || apart(b.axes.col(i))) return true;
  }
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      const Vec3 axis = Vec3::Unit(i).cross(b.axes.col(j));
      if (axis.squaredNorm() > 1e-18 && apart(axis)) return true;
    }
  }
  return false;
}

// Pair pruning for one trial (docs/validation.md "Pair pruning"), on the trial's own copy of
// the model: a finger geom and a band piece may collide only while their boxes are within
// `reach` of each other. Decided at a configuration, the choice holds as long as no point of a
// finger has moved more than `reach` relative to the part: MuJoCo would find no contact in a
// pair left out (its shapes lie inside the boxes), so the trial is the same bit for bit.
class PairPruner {
 public:
  static constexpr double kReach = 1e-3;  // m

  PairPruner(const SimModel::Impl& im, mjModel* m, bool wanted) : im_(im), p_(im.pruning), m_(m) {
    if (!p_.usable) return;
    for (std::size_t f = 0; f < 2; ++f) finger_joint_[f] = m->dof_jntid[im.finger_dof[f]];
    on_ = wanted && (m->opt.integrator == mjINT_EULER || m->opt.integrator == mjINT_IMPLICIT);
    if (on_) return;
    // Not pruned: every pair, in the order MuJoCo's own pairing visits them.
    std::vector<PairPruning::Pair> all{p_.table_pair};
    for (std::size_t f = 0; f < 2; ++f) all.insert(all.end(), p_.pairs[f].begin(), p_.pairs[f].end());
    write(all);
  }

  // Before MuJoCo collides at d->qpos: decides the pairs again once a finger may have moved
  // `kReach` relative to the part since the last decision.
  void update(const mjData* d) {
    if (!on_) return;
    std::array<Mat3, 2> R;
    std::array<Vec3, 2> t;
    bool moved = !decided_;
    for (std::size_t f = 0; f < 2; ++f) {
      finger_in_part(d, f, R[f], t[f]);
      if (decided_ && (R[f] - R_[f]).norm() * p_.finger_radius[f] + (t[f] - t_[f]).norm() > kReach) moved = true;
    }
    if (!moved) return;
    R_ = R;
    t_ = t;
    decided_ = true;
    ++decisions_;
    // Finger f's geoms' boxes, grown by the reach, in the part frame, and their axis-aligned extents.
    std::array<std::vector<OrientedBox>, 2> boxes;
    std::array<std::vector<Vec3>, 2> extents;
    for (std::size_t f = 0; f < 2; ++f) {
      for (const BodyBox& local : p_.finger_boxes[f]) {
        boxes[f].push_back({R[f] * local.centre + t[f], R[f], local.half + Vec3::Constant(kReach)});
        extents[f].push_back(R[f].cwiseAbs() * boxes[f].back().half);
      }
    }
    std::vector<PairPruning::Pair>& kept = kept_;
    kept.assign(1, p_.table_pair);
    for (std::size_t f = 0; f < 2; ++f) {
      const std::size_t ng = p_.finger_geoms[f].size();
      for (std::size_t i = 0; i < p_.pieces.size(); ++i) {
        const BodyBox& piece = p_.piece_boxes[i];
        for (std::size_t k = 0; k < ng; ++k) {
          const Vec3 gap = (boxes[f][k].centre - piece.centre).cwiseAbs() - extents[f][k] - piece.half;
          if (gap.maxCoeff() > 0 || separated(piece, boxes[f][k])) continue;
          kept.push_back(p_.pairs[f][i * ng + k]);
        }
      }
    }
    enabled_ += static_cast<long>(kept.size()) - 1;
    write(kept);
  }

  [[nodiscard]] long decisions() const { return decisions_; }
  [[nodiscard]] long enabled() const { return enabled_; }

 private:
  // Finger f's body frame in the part's, from the joint positions as MuJoCo's kinematics
  // computes it (free part and hand, the finger on a slide joint of the hand).
  void finger_in_part(const mjData* d, std::size_t f, Mat3& R, Vec3& t) const {
    const mjtNum* qp = d->qpos + im_.part_qpos;
    const mjtNum* qh = d->qpos + im_.hand_qpos;
    mjtNum quat_p[4], quat_h[4], quat_f[4], Rp[9], Rf[9], pos_f[3];
    mju_copy4(quat_p, qp + 3);
    mju_normalize4(quat_p);
    mju_copy4(quat_h, qh + 3);
    mju_normalize4(quat_h);
    const int b = im_.finger_body[f];
    mju_mulQuat(quat_f, quat_h, m_->body_quat + 4 * b);
    mju_quat2Mat(Rp, quat_p);
    mju_quat2Mat(Rf, quat_f);
    mjtNum Rh[9];
    mju_quat2Mat(Rh, quat_h);
    mju_rotVecMat(pos_f, m_->body_pos + 3 * b, Rh);
    mju_addTo3(pos_f, qh);
    const int j = finger_joint_[f];
    const int a = m_->jnt_qposadr[j];
    mjtNum axis[3];
    mju_rotVecMat(axis, m_->jnt_axis + 3 * j, Rf);
    mju_addToScl3(pos_f, axis, d->qpos[a] - m_->qpos0[a]);
    const Mat3 RP = mat_of(Rp), RF = mat_of(Rf);
    R = RP.transpose() * RF;
    t = RP.transpose() * (Vec3(pos_f[0], pos_f[1], pos_f[2]) - Vec3(qp[0], qp[1], qp[2]));
  }

  // The copy's pair list becomes `pairs`, each from the compiled model's entry, in this order.
  void write(const std::vector<PairPruning::Pair>& pairs) {
    const mjModel* src = im_.m.get();
    int n = 0;
    for (const PairPruning::Pair& q : pairs) {
      const int c = q.index;
      m_->pair_dim[n] = src->pair_dim[c];
      m_->pair_geom1[n] = q.geom1;
      m_->pair_geom2[n] = q.geom2;
      m_->pair_signature[n] = src->pair_signature[c];
      mju_copy(m_->pair_solref + mjNREF * n, src->pair_solref + mjNREF * c, mjNREF);
      mju_copy(m_->pair_solimp + mjNIMP * n, src->pair_solimp + mjNIMP * c, mjNIMP);
      m_->pair_margin[n] = src->pair_margin[c];
      m_->pair_gap[n] = src->pair_gap[c];
      mju_copy(m_->pair_friction + 5 * n, src->pair_friction + 5 * c, 5);
      ++n;
    }
    m_->npair = n;
  }

  const SimModel::Impl& im_;
  const PairPruning& p_;
  mjModel* m_;
  bool on_ = false, decided_ = false;
  std::array<int, 2> finger_joint_{};
  std::array<Mat3, 2> R_{};
  std::array<Vec3, 2> t_{};
  std::vector<PairPruning::Pair> kept_;
  long decisions_ = 0, enabled_ = 0;
};

// One trial's MuJoCo state and what it has measured so far.
class TrialRun {
 public:
  TrialRun(const SimModel& model, const Plan& plan, const Vec3& load_point_O, const TrialSettings& ts)
      : im_(model.impl()), own_(mj_copyModel(nullptr, im_.m.get()), mj_deleteModel), m_(own_.get()), plan_(plan),
        load_point_O_(load_point_O), ts_(ts), d_(mj_makeData(m_), mj_deleteData) {
    if (!own_ || !d_) throw InputError("MuJoCo could not allocate the model or data of a trial");
    pruner_.emplace(im_, own_.get(), model.physics().pair_pruning);
    fine_step_ = m_->opt.timestep;
    held_step_ = model.physics().held_timestep();
    slip_lost_ = ts.slip_limit * ts.lost_factor;
    rot_lost_ = ts.rotation_limit * ts.lost_factor;
    r_.cycles.assign(static_cast<std::size_t>(ts.cycles), Drift{});
  }
  TrialRun(const TrialRun&) = delete;
  TrialRun& operator=(const TrialRun&) = delete;

  TrialResult run() {
    start();
    bool stop = false;
    long fine_steps = 0, held_steps = 0;
    for (const Phase& phase : plan_.phases) {
      if (stop) break;
      if (phase.reference_at_end && first_reference_) part_pose_W(R_before_grip_, p_before_grip_);
      if (phase.load) record_contacts(phase.name);
      const double dt = phase.window == Window::none ? fine_step_ : held_step_;
      own_->opt.timestep = dt;
      const long n = std::max(1L, std::lround(phase.duration / dt));
      const long before = r_.steps;
      for (long k = 0; k < n && !stop; ++k) stop = !step(phase, k, n);
      (dt == fine_step_ ? fine_steps : held_steps) += r_.steps - before;
      if (stop) break;
      if (phase.reference_at_end) take_reference(phase.name);
    }
    r_.pair_decisions = pruner_->decisions();
    r_.pairs_enabled = r_.pair_decisions > 0 ? static_cast<double>(pruner_->enabled()) / static_cast<double>(r_.pair_decisions) : 0.0;
    r_.simulated_s = held_step_ == fine_step_ ? static_cast<double>(r_.steps) * fine_step_
                                              : static_cast<double>(fine_steps) * fine_step_ +
                                                    static_cast<double>(held_steps) * held_step_;
    r_.success = r_.failed_phase.empty() && !r_.unstable && !r_.lost;
    r_.at_rest = ts_.load > 0 ? load_ended_ && !r_.unstable && !r_.lost &&
                                    r_.rest_motion.slip_mm <= ts_.rest_slip &&
                                    r_.rest_motion.rotation_deg <= ts_.rest_rotation &&
                                    r_.load.slip_mm <= ts_.settle_factor * ts_.slip_limit &&
                                    r_.load.rotation_deg <= ts_.settle_factor * ts_.rotation_limit
                              : r_.success;
    return r_;
  }

 private:
  // The hand above the grasp with the fingers open, at rest.
  void start() {
    const mjModel* m = m_;
    mjData* d = d_.get();
    mj_resetData(m, d);
    const std::vector<Phase>& phases = plan_.phases;
    for (int i = 0; i < 3; ++i) d->qpos[im_.hand_qpos + i] = phases.empty() ? plan_.end_W[i] : phases.front().from[i];
    for (int i = 0; i < 4; ++i) d->qpos[im_.hand_qpos + 3 + i] = plan_.quat[static_cast<std::size_t>(i)];
    for (int i = 0; i < 3; ++i) d->mocap_pos[3 * im_.target_mocap + i] = d->qpos[im_.hand_qpos + i];
    for (int i = 0; i < 4; ++i) d->mocap_quat[4 * im_.target_mocap + i] = plan_.quat[static_cast<std::size_t>(i)];
    for (int f = 0; f < 2; ++f) {
      d->qpos[im_.finger_qpos[f]] = plan_.q_open[static_cast<std::size_t>(f)];
      d->ctrl[im_.finger_actuator[f]] = plan_.q_open[static_cast<std::size_t>(f)];
    }
    pruner_->update(d);
    mj_forward(m, d);
  }

  // Step k + 1 of n of a phase; false once the trial must stop.
  bool step(const Phase& phase, long k, long n) {
    mjData* d = d_.get();
    const double u = static_cast<double>(k + 1) / static_cast<double>(n);
    const Vec3 pos = phase.from + (phase.to - phase.from) * bang_bang(u);
    for (int i = 0; i < 3; ++i) d->mocap_pos[3 * im_.target_mocap + i] = pos[i];
    for (int f = 0; f < 2; ++f) {
      const std::size_t fi = static_cast<std::size_t>(f);
      d->ctrl[im_.finger_actuator[f]] = phase.fingers == Fingers::open ? plan_.q_open[fi] : plan_.q_closed[fi];
    }
    mju_zero(d->xfrc_applied + 6 * im_.part_body, 6);
    if (phase.load) apply_load(static_cast<double>(k + 1) * m_->opt.timestep);
    pruner_->update(d);
    mj_step(m_, d);
    ++r_.steps;
    if (phase.load) track_rest(k, n);
    if (d->warning[mjWARN_BADQACC].number > 0 || d->warning[mjWARN_CONTACTFULL].number > 0 ||
        d->warning[mjWARN_CNSTRFULL].number > 0) {
      r_.unstable = true;
      if (r_.failed_phase.empty()) r_.failed_phase = phase.name;
      return false;
    }
    if (measuring_ && phase.window != Window::none) return measure(phase);
    return true;
  }

  // The test load at time t into the load phase: ramped, along −z, at the load point.
  void apply_load(double t) {
    mjData* d = d_.get();
    const int b = im_.part_body;
    const double F = ts_.load * (ts_.load_ramp > 0 ? std::min(1.0, t / ts_.load_ramp) : 1.0);
    const Mat3 R_WP = mat_of(d->xmat + 9 * b);
    const Vec3 com_W(d->xipos[3 * b], d->xipos[3 * b + 1], d->xipos[3 * b + 2]);
    const Vec3 p_W = Vec3(d->xpos[3 * b], d->xpos[3 * b + 1], d->xpos[3 * b + 2]) + R_WP * load_point_O_ * kM;
    const Vec3 force(0, 0, -F);
    const Vec3 torque = (p_W - com_W).cross(force);
    for (int i = 0; i < 3; ++i) {
      d->xfrc_applied[6 * b + i] = force[i];
      d->xfrc_applied[6 * b + 3 + i] = torque[i];
    }
  }

  // The load's last rest_window: the pose in the hand where it begins, the motion from there at
  // its end (TrialResult::rest_motion).
  void track_rest(long k, long n) {
    const long window = std::max(1L, std::lround(ts_.rest_window / m_->opt.timestep));
    if (k + 1 == std::max(1L, n - window)) relative(R_rest_, p_rest_);
    if (k + 1 == n) {
      Mat3 R;
      Vec3 p;
      relative(R, p);
      r_.rest_motion = {(p - p_rest_).norm() / kM, rotation_angle_deg(R_rest_.transpose() * R)};
      r_.rest_contacts = contacts_now("load end");
      load_ended_ = true;
    }
  }

  // The drift in a measured window since the reference; false once the part is lost.
  bool measure(const Phase& phase) {
    Mat3 R;
    Vec3 p;
    relative(R, p);
    const Drift now{(p - p_ref_).norm() / kM, rotation_angle_deg(R_ref_.transpose() * R)};
    Drift& w = phase.window == Window::cycle ? r_.cycles[static_cast<std::size_t>(phase.cycle)] : r_.load;
    w.slip_mm = std::max(w.slip_mm, now.slip_mm);
    w.rotation_deg = std::max(w.rotation_deg, now.rotation_deg);
    r_.max.slip_mm = std::max(r_.max.slip_mm, now.slip_mm);
    r_.max.rotation_deg = std::max(r_.max.rotation_deg, now.rotation_deg);
    if (r_.failed_phase.empty() && (now.slip_mm > ts_.slip_limit || now.rotation_deg > ts_.rotation_limit)) {
      r_.failed_phase = phase.name;
    }
    for_finger_part_contacts([&](const mjContact& con, bool plate) {
      r_.plate_contact = r_.plate_contact || plate;
      r_.penetration_mm = std::max(r_.penetration_mm, -con.dist / kM);
    });
    if (now.slip_mm > slip_lost_ || now.rotation_deg > rot_lost_) {
      r_.lost = true;
      return false;
    }
    return true;
  }

  // The finger–part contacts now, in frame O, with x_g and up (TrialResult::held).
  void record_contacts(const std::string& at) { r_.held = contacts_now(at); }

  ContactSet contacts_now(const std::string& at) const {
    ContactSet s;
    Mat3 R_WP;
    Vec3 p_WP;
    part_pose_W(R_WP, p_WP);
    s.at = at;
    for_finger_part_contacts([&](const mjContact& con, bool plate) {
      TrialContact c;
      const Vec3 pos_W(con.pos[0], con.pos[1], con.pos[2]);
      c.p_O = R_WP.transpose() * (pos_W - p_WP) / kM;
      // MuJoCo's normal points from geom1 to geom2: into the part when the part is geom2.
      const Vec3 n_W(con.frame[0], con.frame[1], con.frame[2]);
      c.n_O = R_WP.transpose() * (m_->geom_bodyid[con.geom2] == im_.part_body ? n_W : Vec3(-n_W));
      const int g = m_->geom_bodyid[con.geom1] == im_.part_body ? con.geom2 : con.geom1;
      c.finger = m_->geom_bodyid[g] == im_.finger_body[0] ? 1 : 2;
      c.plate = plate;
      c.mu = con.friction[0];
      c.torsion = con.dim >= 4 ? con.friction[2] / kM : 0.0;  // MuJoCo expands [slide, spin, roll] to [slide, slide, spin, roll, roll]
      c.depth_mm = -con.dist / kM;
      const std::vector<int>& tips = im_.tip_geoms[static_cast<std::size_t>(c.finger - 1)];
      const auto it = std::find(tips.begin(), tips.end(), g);
      c.tip = it == tips.end() ? -1 : static_cast<int>(it - tips.begin());
      mjtNum force[6];
      mj_contactForce(m_, d_.get(), static_cast<int>(&con - d_->contact), force);
      c.normal_n = force[0];
      s.contacts.push_back(c);
    });
    const Mat3 R_WH = mat_of(d_->xmat + 9 * im_.hand_body);
    s.x_g_O = R_WP.transpose() * R_WH.col(0);
    s.up_O = R_WP.transpose() * Vec3::UnitZ();
    for (std::size_t f = 0; f < 2; ++f) s.finger_tips[f] = static_cast<int>(im_.tip_geoms[f].size());
    return s;
  }

  // The grip has settled: drift is measured from here. The first time, what the grip did.
  void take_reference(const std::string& phase) {
    relative(R_ref_, p_ref_);
    measuring_ = true;
    record_contacts(phase);
    if (!first_reference_) return;
    r_.tip_contacts = finger_part_contacts(false);
    Mat3 R_WP;
    Vec3 p_WP;
    part_pose_W(R_WP, p_WP);
    r_.grip_shift_mm = (p_WP - p_before_grip_).head<2>().norm() / kM;
    r_.grip_turn_deg = rotation_angle_deg(R_before_grip_.transpose() * R_WP);
    for (int f = 0; f < 2; ++f) {
      const int b = im_.finger_body[f];
      const Vec3 apex_W(d_->xpos[3 * b], d_->xpos[3 * b + 1], d_->xpos[3 * b + 2]);
      r_.apex_s[static_cast<std::size_t>(f)] = (R_WP.transpose() * (apex_W - p_WP)).dot(plan_.xg) / kM;
    }
    first_reference_ = false;
  }

  // The part's pose in the hand frame.
  void relative(Mat3& R_HP, Vec3& p_HP) const {
    const mjData* d = d_.get();
    const Mat3 R_WH = mat_of(d->xmat + 9 * im_.hand_body);
    const Mat3 R_WP = mat_of(d->xmat + 9 * im_.part_body);
    const Vec3 p_WH(d->xpos[3 * im_.hand_body], d->xpos[3 * im_.hand_body + 1], d->xpos[3 * im_.hand_body + 2]);
    const Vec3 p_WP(d->xpos[3 * im_.part_body], d->xpos[3 * im_.part_body + 1], d->xpos[3 * im_.part_body + 2]);
    R_HP = R_WH.transpose() * R_WP;
    p_HP = R_WH.transpose() * (p_WP - p_WH);
  }

  void part_pose_W(Mat3& R, Vec3& p) const {
    R = mat_of(d_->xmat + 9 * im_.part_body);
    p = Vec3(d_->xpos[3 * im_.part_body], d_->xpos[3 * im_.part_body + 1], d_->xpos[3 * im_.part_body + 2]);
  }

  // Calls f(contact, is_plate) for every contact between the part and a finger.
  template <class F>
  void for_finger_part_contacts(F&& f) const {
    for (int i = 0; i < d_->ncon; ++i) {
      const int g1 = d_->contact[i].geom1, g2 = d_->contact[i].geom2;
      const int b1 = m_->geom_bodyid[g1], b2 = m_->geom_bodyid[g2];
      const bool part_pair = b1 == im_.part_body || b2 == im_.part_body;
      const int g = b1 == im_.part_body ? g2 : g1;
      const int b = m_->geom_bodyid[g];
      if (!part_pair || (b != im_.finger_body[0] && b != im_.finger_body[1])) continue;
      f(d_->contact[i], g == im_.plate_geom[0] || g == im_.plate_geom[1]);
    }
  }

  int finger_part_contacts(bool plates_only) const {
    int n = 0;
    for_finger_part_contacts([&](const mjContact&, bool plate) { n += plate == plates_only; });
    return n;
  }

  const SimModel::Impl& im_;
  std::unique_ptr<mjModel, void (*)(mjModel*)> own_;  // the trial's copy: its pair pruning
  const mjModel* m_;
  std::optional<PairPruner> pruner_;
  const Plan& plan_;
  const Vec3& load_point_O_;
  const TrialSettings& ts_;
  std::unique_ptr<mjData, void (*)(mjData*)> d_;
  TrialResult r_;
  bool measuring_ = false;
  bool first_reference_ = true;
  Mat3 R_ref_ = Mat3::Identity(), R_before_grip_ = Mat3::Identity();
  Vec3 p_ref_ = Vec3::Zero(), p_before_grip_ = Vec3::Zero();
  Mat3 R_rest_ = Mat3::Identity();  // the pose in the hand where the load's last rest_window began
  Vec3 p_rest_ = Vec3::Zero();
  bool load_ended_ = false;
  double slip_lost_ = 0.0, rot_lost_ = 0.0;
  double fine_step_ = 0.0, held_step_ = 0.0;  // s: the closes and releases', the held phases'
};

}  // namespace

grasp::HoldRequest hold_request_of(const TrialResult& trial, double mass_g, double gravity, double load_n,
                                   const Vec3& load_point_O, int cone_edges) {
  return hold_request_of(trial.held, mass_g,
                         gravity, load_n, load_point_O, cone_edges);
}

grasp::HoldRequest hold_request_of(const ContactSet& set, double mass_g, double gravity, double load_n,
                                   const Vec3& load_point_O, int cone_edges) {
  grasp::HoldRequest req;
  bool on[2] = {false, false};
  for (const TrialContact& c : set.contacts) {
    grasp::HoldContact h;
    h.contact.p_O = c.p_O;
    h.contact.n_O = c.n_O;
    h.finger = c.finger;
    h.torsion = c.torsion;
    req.contacts.push_back(h);
    on[c.finger - 1] = true;
    req.mu = c.mu;
  }
  if (!on[0] || !on[1]) {
    throw InputError(std::string("sim: the trial made no contact with finger ") + (on[0] ? "2" : "1") +
                     (set.at.empty() ? "" : " at '" + set.at + "'") +
                     ": the hold LP needs both jaws");
  }
  // The LP's jaws push equally along x_g, so it holds no net force along x_g: x_g is taken
  // level (square to up), as the hand holds it. The hand's tilt in a trial is ~1e-6 rad, but a
  // weight with even 1e-5 N along x_g would make the LP infeasible against flat jaws.
  const Vec3 up = set.up_O.normalized();
  req.x_g = (set.x_g_O - set.x_g_O.dot(up) * up).normalized();
  req.cone_edges = cone_edges;
  const Vec3 down = -up;
  req.external.force = (mass_g * 1e-3 * gravity + load_n) * down;
  req.external.torque = load_point_O.cross(load_n * down);
  return req;
}

namespace {

// Per tip of each finger (in tips_bearing's layout): `init`, then add(value, contact) for each
// contact on that tip (plates and contacts without a tip left out).
template <class T, class Add>
std::array<std::vector<T>, 2> per_tip(std::span<const TrialContact> contacts, const std::array<int, 2>& finger_tips,
                                      T init, Add add) {
  std::array<std::vector<T>, 2> out;
  for (std::size_t f = 0; f < 2; ++f) out[f].assign(static_cast<std::size_t>(std::max(finger_tips[f], 0)), init);
  for (const TrialContact& c : contacts) {
    if (c.plate || c.tip < 0 || c.finger < 1 || c.finger > 2) continue;
    std::vector<T>& v = out[static_cast<std::size_t>(c.finger - 1)];
    if (static_cast<std::size_t>(c.tip) < v.size()) v[static_cast<std::size_t>(c.tip)] = add(v[static_cast<std::size_t>(c.tip)], c);
  }
  return out;
}

}  // namespace

std::array<std::vector<bool>, 2> tips_bearing(std::span<const TrialContact> contacts, const std::array<int, 2>& finger_tips) {
  return per_tip(contacts, finger_tips, false, [](bool, const TrialContact&) { return true; });
}

std::array<std::vector<double>, 2> tip_normal_forces(std::span<const TrialContact> contacts,
                                                     const std::array<int, 2>& finger_tips) {
  return per_tip(contacts, finger_tips, 0.0, [](double sum, const TrialContact& c) { return sum + c.normal_n; });
}

bool every_tip_bears(std::span<const TrialContact> contacts, const std::array<int, 2>& finger_tips) {
  if (finger_tips[0] < 1 || finger_tips[1] < 1) return false;
  const auto b = tips_bearing(contacts, finger_tips);
  for (const std::vector<bool>& v : b) {
    if (std::find(v.begin(), v.end(), false) != v.end()) return false;
  }
  return true;
}

TrialResult run_trial(const SimModel& model, const GraspPose& pose, const Vec3& load_point_O,
                      const TrialSettings& ts) {
  ts.validate("sim.trial");
  const Plan plan = plan_trial(model, pose, ts);
  TrialRun run(model, plan, load_point_O, ts);
  return run.run();
}

}  // namespace fingerforge::sim
