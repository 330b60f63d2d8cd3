// Trials after the paper's §6.6 (docs/validation.md "Trials").
#include "fingerforge/sim/trial.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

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
  auto nonneg = [&](double v, const char* key, const char* unit) {
    require(std::isfinite(v) && v >= 0, field + "." + key,
            std::string("expected a value ≥ 0 (") + unit + "), found " + std::to_string(v));
  };
  auto positive = [&](double v, const char* key, const char* unit) {
    require(std::isfinite(v) && v > 0, field + "." + key,
            std::string("expected a value > 0 (") + unit + "), found " + std::to_string(v));
  };
  require(cycles >= 0, field + ".cycles", "expected ≥ 0, found " + std::to_string(cycles));
  positive(lift, "lift", "mm");
  nonneg(carry, "carry", "mm");
  positive(max_acceleration, "max_acceleration", "m/s²");
  positive(approach_height, "approach_height", "mm");
  positive(clearance, "clearance", "mm");
  positive(settle_time, "settle_time", "s");
  positive(release_time, "release_time", "s");
  nonneg(load, "load", "N");
  nonneg(load_time, "load_time", "s");
  nonneg(load_ramp, "load_ramp", "s");
  positive(slip_limit, "slip_limit", "mm");
  positive(rotation_limit, "rotation_limit", "degrees");
  require(std::isfinite(lost_factor) && lost_factor >= 1, field + ".lost_factor",
          "expected ≥ 1, found " + std::to_string(lost_factor));
}

Jaw jaw_of(const SimModel& model, const GraspPose& pose, double clearance) {
  const SimPart& part = model.part();
  const FingerSpec& f = model.fingers();
  const Vec2 xg(std::cos(pose.theta), std::sin(pose.theta)), yg(-std::sin(pose.theta), std::cos(pose.theta));
  Jaw jaw;
  const LineHits h1 = section_hits(part.section, pose.theta, pose.y_o);
  const LineHits h2 = section_hits(part.section, pose.theta, pose.y_o + f.d_f / 2);
  const LineHits h3 = section_hits(part.section, pose.theta, pose.y_o - f.d_f / 2);
  jaw.contacts = h1.first.hit && h2.last.hit && h3.last.hit;
  if (h1.first.hit) jaw.s1 = h1.first.s;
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
  const Vec2 a = tri[0].head<2>(), b = tri[1].head<2>(), c = tri[2].head<2>();
  auto seg = [](const Vec2& p, const Vec2& u, const Vec2& v) {
    const Vec2 d = v - u;
    const double l2 = d.squaredNorm();
    const double t = l2 > 0 ? std::clamp((p - u).dot(d) / l2, 0.0, 1.0) : 0.0;
    return (p - (u + t * d)).norm();
  };
  auto cr = [](const Vec2& u, const Vec2& v, const Vec2& p) {
    return (v.x() - u.x()) * (p.y() - u.y()) - (v.y() - u.y()) * (p.x() - u.x());
  };
  const double area = cr(a, b, c);
  LoadPoint best;
  best.distance = -1;
  for (const Vec3& v : mesh_O.vertices) {
    const Vec2 p = v.head<2>();
    double d = std::min({seg(p, a, b), seg(p, b, c), seg(p, c, a)});
    if (area != 0) {
      const double s = area > 0 ? 1.0 : -1.0;
      if (s * cr(a, b, p) >= 0 && s * cr(b, c, p) >= 0 && s * cr(c, a, p) >= 0) d = 0;
    }
    if (d > best.distance) {
      best.distance = d;
      best.p_O = v;
    }
  }
  best.distance = std::max(best.distance, 0.0);
  return best;
}

TrialResult run_trial(const SimModel& model, const GraspPose& pose, const Vec3& load_point_O,
                      const TrialSettings& ts) {
  ts.validate("sim.trial");
  const SimModel::Impl& im = model.impl();
  const mjModel* m = im.m;
  const SimPart& part = model.part();
  const PhysicsSettings& ph = model.physics();
  const double dt = m->opt.timestep;
  const Jaw jaw = jaw_of(model, pose, ts.clearance);

  // The hand frame H in O, then in W (the part starts at O's axes, lifted onto the table).
  const double c = std::cos(pose.theta), s = std::sin(pose.theta);
  const Vec3 xg(c, s, 0), yg(-s, c, 0);
  const Vec3 part0_W(0, 0, -part.bbox_O.min.z() * kM);
  const Vec3 grasp_W = part0_W + (pose.y_o * yg + part.z_c * Vec3::UnitZ() + jaw.centre * xg) * kM;
  const double quat[4] = {std::cos(pose.theta / 2), 0, 0, std::sin(pose.theta / 2)};

  // Finger servo targets: finger 1's apex sits at x_H = q1, finger 2's at x_H = −q2.
  const double q_open[2] = {(jaw.open1 - jaw.centre) * kM, (jaw.centre - jaw.open2) * kM};
  const double q_closed[2] = {(jaw.open2 - jaw.centre) * kM, (jaw.centre - jaw.open1) * kM};
  const double close_speed = ph.approach_speed();  // m/s
  const double travel = std::max(jaw.contacts ? jaw.s1 - jaw.open1 : jaw.centre - jaw.open1,
                                 jaw.contacts ? jaw.open2 - std::max(jaw.s2, jaw.s3) : jaw.open2 - jaw.centre);
  const double close_time = 1.2 * travel * kM / close_speed + ts.settle_time;

  // The schedule.
  std::vector<Phase> phases;
  Vec3 at = grasp_W + Vec3(0, 0, ts.approach_height * kM);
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

  // The state.
  mjData* d = mj_makeData(m);
  struct Free {
    mjData* d;
    ~Free() { mj_deleteData(d); }
  } free_data{d};
  mj_resetData(m, d);
  for (int i = 0; i < 3; ++i) d->qpos[im.hand_qpos + i] = phases.empty() ? at[i] : phases.front().from[i];
  for (int i = 0; i < 4; ++i) d->qpos[im.hand_qpos + 3 + i] = quat[i];
  for (int i = 0; i < 3; ++i) d->mocap_pos[3 * im.target_mocap + i] = d->qpos[im.hand_qpos + i];
  for (int i = 0; i < 4; ++i) d->mocap_quat[4 * im.target_mocap + i] = quat[i];
  for (int f = 0; f < 2; ++f) {
    d->qpos[im.finger_qpos[f]] = q_open[f];
    d->ctrl[im.finger_actuator[f]] = q_open[f];
  }
  mj_forward(m, d);

  TrialResult r;
  r.cycles.assign(static_cast<std::size_t>(ts.cycles), Drift{});
  bool measuring = false;
  Mat3 R_ref = Mat3::Identity();
  Vec3 p_ref = Vec3::Zero();
  bool first_reference = true;
  const double slip_lost = ts.slip_limit * ts.lost_factor, rot_lost = ts.rotation_limit * ts.lost_factor;

  auto relative = [&](Mat3& R_HP, Vec3& p_HP) {
    const Mat3 R_WH = mat_of(d->xmat + 9 * im.hand_body);
    const Mat3 R_WP = mat_of(d->xmat + 9 * im.part_body);
    const Vec3 p_WH(d->xpos[3 * im.hand_body], d->xpos[3 * im.hand_body + 1], d->xpos[3 * im.hand_body + 2]);
    const Vec3 p_WP(d->xpos[3 * im.part_body], d->xpos[3 * im.part_body + 1], d->xpos[3 * im.part_body + 2]);
    R_HP = R_WH.transpose() * R_WP;
    p_HP = R_WH.transpose() * (p_WP - p_WH);
  };
  // Calls f(contact, is_plate) for every contact between the part and a finger.
  auto for_finger_part_contacts = [&](auto&& f) {
    for (int i = 0; i < d->ncon; ++i) {
      const int g1 = d->contact[i].geom1, g2 = d->contact[i].geom2;
      const int b1 = m->geom_bodyid[g1], b2 = m->geom_bodyid[g2];
      const bool part_pair = b1 == im.part_body || b2 == im.part_body;
      const int g = b1 == im.part_body ? g2 : g1;
      const int b = m->geom_bodyid[g];
      if (!part_pair || (b != im.finger_body[0] && b != im.finger_body[1])) continue;
      f(d->contact[i], g == im.plate_geom[0] || g == im.plate_geom[1]);
    }
  };
  auto finger_part_contacts = [&](bool plates_only) {
    int n = 0;
    for_finger_part_contacts([&](const mjContact&, bool plate) { n += plate == plates_only; });
    return n;
  };

  auto part_pose_W = [&](Mat3& R, Vec3& p) {
    R = mat_of(d->xmat + 9 * im.part_body);
    p = Vec3(d->xpos[3 * im.part_body], d->xpos[3 * im.part_body + 1], d->xpos[3 * im.part_body + 2]);
  };
  Mat3 R_before_grip = Mat3::Identity();
  Vec3 p_before_grip = Vec3::Zero();

  bool stop = false;
  for (const Phase& ph_ : phases) {
    if (stop) break;
    if (ph_.reference_at_end && first_reference) part_pose_W(R_before_grip, p_before_grip);
    const long n = std::max(1L, std::lround(ph_.duration / dt));
    for (long k = 0; k < n && !stop; ++k) {
      const double u = static_cast<double>(k + 1) / static_cast<double>(n);
      const Vec3 pos = ph_.from + (ph_.to - ph_.from) * bang_bang(u);
      for (int i = 0; i < 3; ++i) d->mocap_pos[3 * im.target_mocap + i] = pos[i];
      for (int f = 0; f < 2; ++f) {
        d->ctrl[im.finger_actuator[f]] = ph_.fingers == Fingers::open ? q_open[f] : q_closed[f];
      }
      mju_zero(d->xfrc_applied + 6 * im.part_body, 6);
      if (ph_.load) {
        const double t = (k + 1) * dt;
        const double F = ts.load * (ts.load_ramp > 0 ? std::min(1.0, t / ts.load_ramp) : 1.0);
        const Mat3 R_WP = mat_of(d->xmat + 9 * im.part_body);
        const Vec3 com_W(d->xipos[3 * im.part_body], d->xipos[3 * im.part_body + 1], d->xipos[3 * im.part_body + 2]);
        const Vec3 p_W = Vec3(d->xpos[3 * im.part_body], d->xpos[3 * im.part_body + 1], d->xpos[3 * im.part_body + 2]) +
                         R_WP * load_point_O * kM;
        const Vec3 force(0, 0, -F);
        const Vec3 torque = (p_W - com_W).cross(force);
        for (int i = 0; i < 3; ++i) {
          d->xfrc_applied[6 * im.part_body + i] = force[i];
          d->xfrc_applied[6 * im.part_body + 3 + i] = torque[i];
        }
      }
      mj_step(m, d);
      ++r.steps;
      if (d->warning[mjWARN_BADQACC].number > 0 || d->warning[mjWARN_CONTACTFULL].number > 0 ||
          d->warning[mjWARN_CNSTRFULL].number > 0) {
        r.unstable = true;
        if (r.failed_phase.empty()) r.failed_phase = ph_.name;
        stop = true;
        break;
      }
      if (measuring && ph_.window != Window::none) {
        Mat3 R;
        Vec3 p;
        relative(R, p);
        const Drift now{(p - p_ref).norm() / kM, rotation_angle_deg(R_ref.transpose() * R)};
        Drift& w = ph_.window == Window::cycle ? r.cycles[static_cast<std::size_t>(ph_.cycle)] : r.load;
        w.slip_mm = std::max(w.slip_mm, now.slip_mm);
        w.rotation_deg = std::max(w.rotation_deg, now.rotation_deg);
        r.max.slip_mm = std::max(r.max.slip_mm, now.slip_mm);
        r.max.rotation_deg = std::max(r.max.rotation_deg, now.rotation_deg);
        if (r.failed_phase.empty() && (now.slip_mm > ts.slip_limit || now.rotation_deg > ts.rotation_limit)) {
          r.failed_phase = ph_.name;
        }
        for_finger_part_contacts([&](const mjContact& con, bool plate) {
          r.plate_contact = r.plate_contact || plate;
          r.penetration_mm = std::max(r.penetration_mm, -con.dist / kM);
        });
        if (now.slip_mm > slip_lost || now.rotation_deg > rot_lost) {
          r.lost = true;
          stop = true;
        }
      }
    }
    if (stop) break;
    if (ph_.reference_at_end) {
      relative(R_ref, p_ref);
      measuring = true;
      if (first_reference) {
        r.tip_contacts = finger_part_contacts(false);
        Mat3 R_WP;
        Vec3 p_WP;
        part_pose_W(R_WP, p_WP);
        r.grip_shift_mm = (p_WP - p_before_grip).head<2>().norm() / kM;
        r.grip_turn_deg = rotation_angle_deg(R_before_grip.transpose() * R_WP);
        for (int f = 0; f < 2; ++f) {
          const int b = im.finger_body[f];
          const Vec3 apex_W(d->xpos[3 * b], d->xpos[3 * b + 1], d->xpos[3 * b + 2]);
          r.apex_s[f] = (R_WP.transpose() * (apex_W - p_WP)).dot(xg) / kM;
        }
        first_reference = false;
      }
    }
  }
  r.simulated_s = static_cast<double>(r.steps) * dt;
  r.success = r.failed_phase.empty() && !r.unstable && !r.lost;
  return r;
}

}  // namespace fingerforge::sim
