// The MuJoCo model of a part and a finger pair (docs/validation.md "Model").
#include "fingerforge/sim/model.hpp"

#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <mutex>
#include <sstream>

#include "fingerforge/core/error.hpp"
#include "model_impl.hpp"

namespace fingerforge::sim {

namespace {

constexpr double kM = 1e-3;   // m per mm
constexpr double kKg = 1e-3;  // kg per g

// Collision groups (MuJoCo contype/conaffinity bits): the table touches only the part's
// hull; the fingers touch only the part's band pieces.
constexpr int kTableBit = 1;
constexpr int kBandBit = 2;
constexpr int kFingerBit = 4;
constexpr double kTipCrownMm = 0.02;

std::string num(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.10g", v);
  return b;
}

std::string vec(double x, double y, double z) { return num(x) + " " + num(y) + " " + num(z); }

void require(bool ok, const std::string& field, const std::string& what) {
  if (!ok) throw InputError(field + ": " + what);
}

// The tip's cross-section in F (mm): a half-disc of radius r whose apex is at x = 0, on a
// stem back to the base face at x = −h_t; when h_t ≤ r, the part of the circle in front of
// the base face (docs/fingers.md "The shape").
Polygon2 tip_polygon(const FingerShape& f) {
  const double r = f.tip_radius, ht = f.tip_depth;
  constexpr int kArc = 16;
  Polygon2 p;
  const double a0 = ht > r ? M_PI / 2 : std::acos((r - ht) / r);
  for (int i = 0; i <= kArc; ++i) {
    const double a = -a0 + 2 * a0 * i / kArc;
    p.emplace_back(-r + r * std::cos(a), r * std::sin(a));
  }
  if (ht > r) {
    p.emplace_back(-ht, r);
    p.emplace_back(-ht, -r);
  }
  return p;
}

std::string prism_vertices(const Polygon2& poly, double z0, double z1, const Vec2& shift = Vec2::Zero()) {
  std::string s;
  s.reserve(poly.size() * 2 * 36);
  for (double z : {z0, z1}) {
    for (const Vec2& v : poly) {
      s += vec((v.x() + shift.x()) * kM, (v.y() + shift.y()) * kM, z * kM);
      s += ' ';
    }
  }
  return s;
}

void quiet_warnings(const char*) {}
[[noreturn]] void throw_error(const char* msg) { throw std::runtime_error(std::string("MuJoCo: ") + msg); }

// The box of a geom's collision shape in its body's frame: a mesh's vertices (MuJoCo collides
// their hull) or a box's corners; false for other types.
bool geom_body_box(const mjModel* m, int g, BodyBox& box) {
  std::vector<Vec3> local;
  if (m->geom_type[g] == mjGEOM_MESH) {
    const int mesh = m->geom_dataid[g];
    const float* v = m->mesh_vert + 3 * m->mesh_vertadr[mesh];
    for (int i = 0; i < m->mesh_vertnum[mesh]; ++i) local.emplace_back(v[3 * i], v[3 * i + 1], v[3 * i + 2]);
  } else if (m->geom_type[g] == mjGEOM_BOX) {
    const mjtNum* h = m->geom_size + 3 * g;
    for (int c = 0; c < 8; ++c) local.emplace_back(c & 1 ? h[0] : -h[0], c & 2 ? h[1] : -h[1], c & 4 ? h[2] : -h[2]);
  } else {
    return false;
  }
  mjtNum R[9];
  mju_quat2Mat(R, m->geom_quat + 4 * g);
  Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (const Vec3& p : local) {
    Vec3 b;
    for (int i = 0; i < 3; ++i) b[i] = m->geom_pos[3 * g + i] + R[3 * i] * p[0] + R[3 * i + 1] * p[1] + R[3 * i + 2] * p[2];
    lo = lo.cwiseMin(b);
    hi = hi.cwiseMax(b);
  }
  // Widened by the geom's margin (0 here: contacts start at touch) and a rounding allowance.
  const double grow = m->geom_margin[g] + 1e-9;
  box.centre = (lo + hi) / 2;
  box.half = (hi - lo) / 2 + Vec3::Constant(grow);
  return true;
}

// The pair pruning's view of a compiled model: the band pieces, each finger's geoms, and the
// compiled pairs of each (not usable when a pair is missing).
PairPruning pair_pruning(const mjModel* m, int part_body, const std::array<int, 2>& finger_body) {
  PairPruning p;
  for (int g = 0; g < m->ngeom; ++g) {
    const int b = m->geom_bodyid[g];
    BodyBox box;
    if (b == part_body && (m->geom_conaffinity[g] & kBandBit) != 0) {
      if (!geom_body_box(m, g, box)) return {};
      p.pieces.push_back(g);
      p.piece_boxes.push_back(box);
    }
    for (std::size_t f = 0; f < 2; ++f) {
      if (b != finger_body[f]) continue;
      if (!geom_body_box(m, g, box)) return {};
      p.finger_geoms[f].push_back(g);
      p.finger_boxes[f].push_back(box);
      for (int c = 0; c < 8; ++c) {
        const Vec3 corner = box.centre + Vec3(c & 1 ? box.half.x() : -box.half.x(), c & 2 ? box.half.y() : -box.half.y(),
                                              c & 4 ? box.half.z() : -box.half.z());
        p.finger_radius[f] = std::max(p.finger_radius[f], corner.norm());
      }
    }
  }
  // The compiled pairs in the order MuJoCo's own pairing would visit them: the table's first,
  // then finger 1's geoms against each piece, then finger 2's.
  auto find = [&](int g1, int g2) {
    for (int k = 0; k < m->npair; ++k) {
      if ((m->pair_geom1[k] == g1 && m->pair_geom2[k] == g2) || (m->pair_geom1[k] == g2 && m->pair_geom2[k] == g1)) return k;
    }
    return -1;
  };
  const int table = mj_name2id(m, mjOBJ_GEOM, "table"), hull = mj_name2id(m, mjOBJ_GEOM, "hull");
  p.table_pair = {find(table, hull), table, hull};
  for (std::size_t f = 0; f < 2; ++f) {
    p.pairs[f].resize(p.pieces.size() * p.finger_geoms[f].size());
    for (std::size_t i = 0; i < p.pieces.size(); ++i) {
      for (std::size_t k = 0; k < p.finger_geoms[f].size(); ++k) {
        const int g = p.finger_geoms[f][k];
        p.pairs[f][i * p.finger_geoms[f].size() + k] = {find(p.pieces[i], g), p.pieces[i], g};
      }
    }
  }
  for (std::size_t f = 0; f < 2; ++f)
    for (const PairPruning::Pair& q : p.pairs[f])
      if (q.index < 0) return {};
  if (p.table_pair.index < 0 || m->opt.collision != mjCOL_PAIR) return {};
  p.usable = true;
  return p;
}

std::mutex& compile_mutex() {
  static std::mutex m;
  return m;
}

}  // namespace

void install_mujoco_error_handler() { mju_user_error = throw_error; }

void PhysicsSettings::validate(const std::string& field) const {
  auto positive = [&](double v, const char* key, const char* unit) {
    require(std::isfinite(v) && v > 0, field + "." + key, std::string("expected a value > 0 (") + unit + "), found " + num(v));
  };
  positive(grip_force, "grip_force", "N");
  positive(finger_mass, "finger_mass", "g");
  positive(closing_speed, "closing_speed", "mm/s");
  if (finger_damping) positive(*finger_damping, "finger_damping", "N·s/m");
  positive(finger_servo_gain, "finger_servo_gain", "N/m");
  positive(hand_mass, "hand_mass", "g");
  positive(timestep, "timestep", "s");
  require(held_step_factor >= 1, field + ".held_step_factor", "expected ≥ 1, found " + std::to_string(held_step_factor));
  positive(contact_time_constant, "contact_time_constant", "s");
  require(contact_time_constant >= 2 * timestep - 1e-15, field + ".contact_time_constant",
          "expected at least two timesteps (" + num(2 * timestep) + " s), found " + num(contact_time_constant) +
              " (MuJoCo would stiffen it silently)");
  positive(contact_damping_ratio, "contact_damping_ratio", "1");
  require(contact_dmin > 0 && contact_dmin <= contact_dmax && contact_dmax < 1, field + ".contact_dmin",
          "expected 0 < contact_dmin ≤ contact_dmax < 1, found " + num(contact_dmin) + " and " + num(contact_dmax));
  positive(contact_width, "contact_width", "mm");
  positive(friction_impedance_ratio, "friction_impedance_ratio", "1");
  require(solver_iterations >= 1, field + ".solver_iterations", "expected ≥ 1, found " + std::to_string(solver_iterations));
  require(noslip_iterations >= 0, field + ".noslip_iterations", "expected ≥ 0, found " + std::to_string(noslip_iterations));
  require(std::isfinite(table_friction) && table_friction >= 0, field + ".table_friction",
          "expected µ ≥ 0, found " + num(table_friction));
  if (friction) positive(*friction, "friction", "µ");
  if (tip_torsion) {
    require(std::isfinite(*tip_torsion) && *tip_torsion >= 0, field + ".tip_torsion",
            "expected a value ≥ 0 (mm; 0: point contacts), found " + num(*tip_torsion));
  }
  require(std::isfinite(gravity) && gravity >= 0, field + ".gravity", "expected ≥ 0 (m/s²), found " + num(gravity));
}

void CollisionSettings::validate(const std::string& field) const {
  decomposition.validate(field);
  require(std::isfinite(band_margin) && band_margin >= 0, field + ".band_margin",
          "expected ≥ 0 (mm), found " + num(band_margin));
  require(hull_directions >= 6, field + ".hull_directions", "expected ≥ 6, found " + std::to_string(hull_directions));
}

SimPart make_sim_part(std::string name, TriangleMesh mesh_O, double mass_g, double friction,
                      const Mat3& inertia_per_density, double volume_mm3, double z_c, const FingerShape& fingers,
                      const CollisionSettings& collision) {
  collision.validate("sim.collision");
  require(mass_g > 0, "part " + name + ": mass", "expected > 0 g, found " + num(mass_g));
  require(volume_mm3 > 0, "part " + name + ": volume", "expected a closed mesh with volume > 0");
  SimPart p;
  p.name = std::move(name);
  p.mass_g = mass_g;
  p.friction = friction;
  p.inertia_g_mm2 = inertia_per_density * (mass_g / volume_mm3);
  p.z_c = z_c;
  p.bbox_O = bounding_box(mesh_O.vertices);
  p.section = cross_section(mesh_O, z_c);
  const double lo = std::max(p.bbox_O.min.z(), z_c - fingers.tip_height / 2 - collision.band_margin);
  std::optional<ContactSlab> tips;
  if (collision.tip_slab) {
    tips = ContactSlab{lo, std::min(p.bbox_O.max.z(), z_c + fingers.tip_height / 2 + collision.band_margin), z_c};
  }
  p.collision = decompose_band(mesh_O, lo, p.bbox_O.max.z(), collision.decomposition, tips);
  p.hull_points = support_points(mesh_O.vertices, collision.hull_directions);
  p.mesh_O = std::move(mesh_O);
  return p;
}

double tip_contact_length_mm(const SimPart& part, const FingerShape& f) {
  const double lo = std::max(part.z_c - f.tip_height / 2, part.bbox_O.min.z());
  const double hi = std::min(part.z_c + f.tip_height / 2, part.bbox_O.max.z());
  return std::max(0.0, hi - lo);
}

// A line contact of length L under uniform pressure p = F/L turned about its middle: each
// element dx at distance |x| resists with µ·p·|x|·dx, so M = µ·(F/L)·2·∫₀^{L/2} x dx = µ·F·L/4
// (docs/validation.md "Torsional friction").
double tip_torsion_mm(const SimPart& part, const FingerShape& f, const PhysicsSettings& ph) {
  if (ph.tip_torsion) return *ph.tip_torsion;
  return ph.friction.value_or(part.friction) * tip_contact_length_mm(part, f) / 4;
}

double tip_stiffness_n_per_mm(const PhysicsSettings& ph, double part_mass_g) {
  constexpr double kFitted = 1.215;  // κ (model.hpp)
  const double fingers_g = 2.0 * ph.finger_mass;
  const double m_eff_kg = part_mass_g * fingers_g / (part_mass_g + fingers_g) / 1000.0;
  const double d = ph.contact_dmin;
  const double tau = ph.contact_time_constant, zeta = ph.contact_damping_ratio;
  const double n_per_m = kFitted * m_eff_kg * d * d / ((1.0 - d) * ph.contact_dmax * ph.contact_dmax * tau * tau * zeta * zeta);
  return n_per_m / 1000.0;
}

std::string model_mjcf(const SimPart& part, const FingerShape& f, const PhysicsSettings& ph) {
  ph.validate("sim.physics");
  const double mu = ph.friction.value_or(part.friction);
  const double torsion = tip_torsion_mm(part, f, ph);
  // The tips' contacts: condim 4 (sliding and torsion) when they have torsional friction; MuJoCo
  // takes the larger condim and each larger coefficient of a pair (the part's pieces have none).
  const std::string tip_friction = torsion > 0 ? "condim=\"4\" friction=\"" + num(mu) + " " + num(torsion * kM) + " 0\""
                                               : "friction=\"" + num(mu) + " 0 0\"";
  std::ostringstream x;
  x << "<mujoco model=\"fingerforge " << part.name << "\">\n"
    << "  <compiler angle=\"radian\" inertiafromgeom=\"false\" balanceinertia=\"true\"/>\n"
    << "  <option timestep=\"" << num(ph.timestep) << "\" gravity=\"0 0 " << num(-ph.gravity)
    << "\" cone=\"elliptic\" impratio=\"" << num(ph.friction_impedance_ratio) << "\" iterations=\""
    << ph.solver_iterations << "\" noslip_iterations=\"" << ph.noslip_iterations << "\" collision=\"predefined\"/>\n"
    << "  <size njmax=\"600\" nconmax=\"150\"/>\n"
    << "  <default>\n"
    << "    <geom condim=\"3\" solref=\"" << num(ph.contact_time_constant) << " " << num(ph.contact_damping_ratio)
    << "\" solimp=\"" << num(ph.contact_dmin) << " " << num(ph.contact_dmax) << " " << num(ph.contact_width * kM)
    << "\"/>\n"
    << "  </default>\n"
    << "  <asset>\n";
  // The part's hull (MuJoCo takes the hull of a vertex list) and its band pieces.
  x << "    <mesh name=\"hull\" vertex=\"";
  for (const Vec3& v : part.hull_points) x << vec(v.x() * kM, v.y() * kM, v.z() * kM) << ' ';
  x << "\"/>\n";
  for (std::size_t i = 0; i < part.collision.prisms.size(); ++i) {
    const ConvexPrism& pr = part.collision.prisms[i];
    x << "    <mesh name=\"piece" << i << "\" vertex=\"" << prism_vertices(pr.polygon, pr.z0, pr.z1) << "\"/>\n";
  }
  // The tip's middle (on the contact plane) stands kTipCrownMm prouder than its ends (the arc
  // pushed out along its normals): MuJoCo 2.2 gives one contact per pair of convex geoms, and
  // against a flat wall a straight half-cylinder's deepest points form a line, of which it
  // would take an arbitrary end; crowned, the contact is at the contact plane, SPEC §2's
  // point contact, wherever the wall is vertical.
  {
    Polygon2 crown = tip_polygon(f);
    for (Vec2& v : crown) {
      const Vec2 n(v.x() + f.tip_radius, v.y());
      if (v.x() > -f.tip_radius + 1e-12 && n.norm() > 0) v += n.normalized() * kTipCrownMm;
    }
    x << "    <mesh name=\"tip\" vertex=\"" << prism_vertices(tip_polygon(f), -f.tip_height / 2, -f.tip_height / 2)
      << ' ' << prism_vertices(crown, 0, 0) << ' ' << prism_vertices(tip_polygon(f), f.tip_height / 2, f.tip_height / 2)
      << "\"/>\n";
  }
  x << "  </asset>\n"
    << "  <worldbody>\n"
    << "    <geom name=\"table\" type=\"plane\" size=\"5 5 0.1\" contype=\"" << kTableBit << "\" conaffinity=\""
    << kTableBit << "\" friction=\"" << num(ph.table_friction) << " 0 0\"/>\n";
  // The part, its frame O at the body origin (the COM).
  const Mat3& I = part.inertia_g_mm2;
  const double ik = kKg * kM * kM;
  x << "    <body name=\"part\" pos=\"" << vec(0, 0, -part.bbox_O.min.z() * kM) << "\">\n"
    << "      <freejoint name=\"part\"/>\n"
    << "      <inertial pos=\"0 0 0\" mass=\"" << num(part.mass_g * kKg) << "\" fullinertia=\"" << num(I(0, 0) * ik)
    << " " << num(I(1, 1) * ik) << " " << num(I(2, 2) * ik) << " " << num(I(0, 1) * ik) << " " << num(I(0, 2) * ik)
    << " " << num(I(1, 2) * ik) << "\"/>\n"
    << "      <geom name=\"hull\" type=\"mesh\" mesh=\"hull\" contype=\"" << kTableBit << "\" conaffinity=\""
    << kTableBit << "\" friction=\"" << num(mu) << " 0 0\"/>\n";
  for (std::size_t i = 0; i < part.collision.prisms.size(); ++i) {
    x << "      <geom name=\"piece" << i << "\" type=\"mesh\" mesh=\"piece" << i << "\" contype=\"" << kBandBit
      << "\" conaffinity=\"" << kBandBit << "\" friction=\"" << num(mu) << " 0 0\"/>\n";
  }
  x << "    </body>\n";
  // The hand (frame H) and its mocap target, both at the origin so that the weld's
  // reference pose is the identity; each trial places them.
  const double datum = f.datum_height();
  x << "    <body name=\"target\" mocap=\"true\"/>\n"
    << "    <body name=\"hand\">\n"
    << "      <freejoint name=\"hand\"/>\n"
    << "      <inertial pos=\"" << vec(0, 0, (datum + 40) * kM) << "\" mass=\"" << num(ph.hand_mass * kKg)
    << "\" diaginertia=\"" << vec(3e-3, 1e-3, 3e-3) << "\"/>\n";
  const double plate_x = -(f.tip_depth + f.base_width / 2);
  // The plate's collision box stops 1 mm above the part's top: nothing higher can touch it,
  // and a smaller box is tested against fewer of the part's pieces at every step.
  const double plate_top = std::min(datum, part.bbox_O.max.z() - part.z_c + 1.0);
  const double plate_z = (plate_top - f.tip_height / 2) / 2;
  const double plate_hz = (plate_top + f.tip_height / 2) / 2;
  const double inertial_z = (datum - f.tip_height / 2) / 2;
  const double m_f = ph.finger_mass * kKg;
  const double Lx = f.base_width * kM, Ly = f.base_length * kM, Lz = (datum + f.tip_height / 2) * kM;
  for (int finger = 1; finger <= 2; ++finger) {
    x << "      <body name=\"finger" << finger << "\"" << (finger == 2 ? " quat=\"0 0 0 1\"" : "") << ">\n"
      << "        <joint name=\"finger" << finger << "\" type=\"slide\" axis=\"1 0 0\" limited=\"false\" damping=\""
      << num(ph.damping()) << "\"/>\n"
      << "        <inertial pos=\"" << vec(plate_x * kM, 0, inertial_z * kM) << "\" mass=\"" << num(m_f)
      << "\" diaginertia=\"" << vec(m_f / 12 * (Ly * Ly + Lz * Lz), m_f / 12 * (Lx * Lx + Lz * Lz),
                                    m_f / 12 * (Lx * Lx + Ly * Ly))
      << "\"/>\n";
    // The tips of the shape's list, in the finger's frame (finger 2's body is turned about z).
    const std::vector<Tip>& tips = f.finger_tips(finger);
    const std::vector<double> offsets = f.tip_offsets_F(finger);
    for (std::size_t t = 0; t < offsets.size(); ++t) {
      x << "        <geom name=\"tip" << finger << "_" << t << "\" type=\"mesh\" mesh=\"tip\" pos=\""
        << vec((tips[t].depth - f.tip_depth) * kM, offsets[t] * kM, 0) << "\" contype=\"" << kFingerBit << "\" conaffinity=\"" << kBandBit
        << "\" " << tip_friction << "/>\n";
    }
    x << "        <geom name=\"plate" << finger << "\" type=\"box\" pos=\"" << vec(plate_x * kM, 0, plate_z * kM)
      << "\" size=\"" << vec(f.base_width / 2 * kM, f.base_length / 2 * kM, plate_hz * kM) << "\" contype=\""
      << kFingerBit << "\" conaffinity=\"" << kBandBit << "\" friction=\"" << num(mu) << " 0 0\"/>\n"
      << "      </body>\n";
  }
  x << "    </body>\n"
    << "  </worldbody>\n";
  // Every pair that can touch, listed (MuJoCo's "predefined" collisions) in the order and with
  // the parameters MuJoCo's own pairing would give them (the larger condim and coefficients,
  // the shared solref and solimp): the table and the hull, then each finger's geoms against the
  // band pieces, piece by piece. A trial's pair pruning keeps the ones that may touch.
  {
    const std::string common = "solref=\"" + num(ph.contact_time_constant) + " " + num(ph.contact_damping_ratio) +
                               "\" solimp=\"" + num(ph.contact_dmin) + " " + num(ph.contact_dmax) + " " +
                               num(ph.contact_width * kM) + "\"";
    const std::string table_mu = num(std::max(ph.table_friction, mu));
    x << "  <contact>\n"
      << "    <pair geom1=\"table\" geom2=\"hull\" condim=\"3\" friction=\"" << table_mu << " " << table_mu
      << " 0 0 0\" " << common << "/>\n";
    const std::string tip_pair = torsion > 0 ? "condim=\"4\" friction=\"" + num(mu) + " " + num(mu) + " " + num(torsion * kM) + " 0 0\""
                                             : "condim=\"3\" friction=\"" + num(mu) + " " + num(mu) + " 0 0 0\"";
    const std::string plate_pair = "condim=\"3\" friction=\"" + num(mu) + " " + num(mu) + " 0 0 0\"";
    for (int finger = 1; finger <= 2; ++finger) {
      for (std::size_t i = 0; i < part.collision.prisms.size(); ++i) {
        for (std::size_t t = 0; t < f.finger_tips(finger).size(); ++t) {
          x << "    <pair geom1=\"piece" << i << "\" geom2=\"tip" << finger << "_" << t << "\" " << tip_pair << " "
            << common << "/>\n";
        }
        x << "    <pair geom1=\"piece" << i << "\" geom2=\"plate" << finger << "\" " << plate_pair << " " << common
          << "/>\n";
      }
    }
    x << "  </contact>\n";
  }
  x << "  <equality>\n"
    << "    <weld name=\"grip\" body1=\"hand\" body2=\"target\" solref=\"0.005 1\"/>\n"
    << "  </equality>\n"
    << "  <actuator>\n";
  for (int finger = 1; finger <= 2; ++finger) {
    x << "    <position name=\"finger" << finger << "\" joint=\"finger" << finger << "\" kp=\""
      << num(ph.finger_servo_gain) << "\" forcelimited=\"true\" forcerange=\"" << num(-ph.grip_force) << " "
      << num(ph.grip_force) << "\"/>\n";
  }
  x << "  </actuator>\n"
    << "</mujoco>\n";
  return x.str();
}

SimModel::SimModel(const SimPart& part, const FingerShape& fingers, const PhysicsSettings& physics)
    : part_(part), fingers_(fingers), physics_(physics), mjcf_(model_mjcf(part, fingers, physics)),
      impl_(std::make_unique<Impl>()) {
  // MuJoCo's warnings are counted by the trials (mjData::warning); an application that has
  // not set its own warning handler is spared MuJoCo's default one (stdout and MUJOCO_LOG.TXT).
  static std::once_flag quiet;
  std::call_once(quiet, [] {
    if (mju_user_warning == nullptr) mju_user_warning = quiet_warnings;
  });
  char error[1024] = "";
  {
    // mj_loadXML keeps global state (the last model, for mj_saveLastXML): one at a time.
    std::lock_guard<std::mutex> lock(compile_mutex());
    // ~2 MB: never on the stack; its files freed by mj_deleteVFS however this block is left.
    const auto delete_vfs = [](mjVFS* v) {
      mj_deleteVFS(v);
      delete v;
    };
    std::unique_ptr<mjVFS, decltype(delete_vfs)> vfs(new mjVFS, delete_vfs);
    mj_defaultVFS(vfs.get());
    const char* name = "fingerforge.xml";
    if (mj_makeEmptyFileVFS(vfs.get(), name, static_cast<int>(mjcf_.size())) != 0) {
      throw InputError("part " + part.name + ": MuJoCo's virtual file system refused the model");
    }
    const int slot = mj_findFileVFS(vfs.get(), name);
    std::memcpy(vfs->filedata[slot], mjcf_.data(), mjcf_.size());
    impl_->m.reset(mj_loadXML(name, vfs.get(), error, sizeof error));
  }
  if (!impl_->m) throw InputError("part " + part.name + ": MuJoCo refused the model: " + error);
  const mjModel* m = impl_->m.get();
  impl_->part_body = mj_name2id(m, mjOBJ_BODY, "part");
  impl_->hand_body = mj_name2id(m, mjOBJ_BODY, "hand");
  impl_->target_mocap = m->body_mocapid[mj_name2id(m, mjOBJ_BODY, "target")];
  impl_->part_qpos = m->jnt_qposadr[mj_name2id(m, mjOBJ_JOINT, "part")];
  impl_->hand_qpos = m->jnt_qposadr[mj_name2id(m, mjOBJ_JOINT, "hand")];
  for (int i = 0; i < 2; ++i) {
    const std::string n = "finger" + std::to_string(i + 1);
    const int j = mj_name2id(m, mjOBJ_JOINT, n.c_str());
    impl_->finger_qpos[i] = m->jnt_qposadr[j];
    impl_->finger_dof[i] = m->jnt_dofadr[j];
    impl_->finger_actuator[i] = mj_name2id(m, mjOBJ_ACTUATOR, n.c_str());
    impl_->plate_geom[i] = mj_name2id(m, mjOBJ_GEOM, ("plate" + std::to_string(i + 1)).c_str());
    impl_->finger_body[i] = mj_name2id(m, mjOBJ_BODY, n.c_str());
    for (int t = 0;; ++t) {
      const int g = mj_name2id(m, mjOBJ_GEOM, ("tip" + std::to_string(i + 1) + "_" + std::to_string(t)).c_str());
      if (g < 0) break;
      impl_->tip_geoms[i].push_back(g);
    }
  }
  impl_->pruning = pair_pruning(m, impl_->part_body, impl_->finger_body);
}

SimModel::~SimModel() = default;

std::size_t SimModel::geoms() const { return static_cast<std::size_t>(impl_->m->ngeom); }

}  // namespace fingerforge::sim
