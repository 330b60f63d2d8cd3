// The job file reader (issue 4 "Job file").
#include "fingerforge/design/job.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <functional>
#include <map>
#include <set>
#include <sstream>

#include "fingerforge/core/error.hpp"
#include "fingerforge/core/io.hpp"
#include "fingerforge/core/fields_json.hpp"

namespace fingerforge {

namespace fs = std::filesystem;

std::string nearest_key(const std::string& key, const std::vector<std::string>& valid) {
  std::string best;
  std::size_t best_d = std::string::npos;
  for (const std::string& v : valid) {
    // Levenshtein distance, two rows.
    std::vector<std::size_t> prev(v.size() + 1), cur(v.size() + 1);
    for (std::size_t j = 0; j <= v.size(); ++j) prev[j] = j;
    for (std::size_t i = 1; i <= key.size(); ++i) {
      cur[0] = i;
      for (std::size_t j = 1; j <= v.size(); ++j) {
        cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (key[i - 1] == v[j - 1] ? 0 : 1)});
      }
      std::swap(prev, cur);
    }
    if (prev[v.size()] < best_d) {
      best_d = prev[v.size()];
      best = v;
    }
  }
  // Close means at most half the key's length away (and at least a few letters).
  if (best_d == std::string::npos || best_d > std::max<std::size_t>(2, key.size() / 2)) return "";
  return best;
}

namespace {

// Reads one YAML document into a Job, naming "<source>:<line>: <field>" in every error.
class Reader {
 public:
  Reader(std::string source, fs::path base) : source_(std::move(source)), base_(std::move(base)) {}

  Job read(const YAML::Node& root) {
    Job job;
    if (!root.IsDefined() || root.IsNull()) fail(root, "job", "the job file is empty; expected a mapping with 'parts'");
    expect_map(root, "job");
    std::vector<std::string> top = {"method"};
    auto section_key = [&]<class T>(const char* name, T Job::*, const FieldInfo&) { top.push_back(name); };
    Job::sections(section_key);
    top.insert(top.end(), {"tessellation", "parts"});
    keys(root, "", top);
    if (const YAML::Node m = root["method"]) {
      const std::string name = text(m, "method");
      const auto method = parse_method(name);
      if (!method) {
        fail(m, "method", "expected 'physical' (the default: the paper's method with the gripper's stroke and the "
                          "finger collision, SPEC §11) or 'paper' (SPEC §§1–9 exactly), found '" + name + "'");
      }
      job.method = *method;
    }
    auto read_section = [&]<class T>(const char* name, T Job::*m, const FieldInfo& info) {
      if (const YAML::Node n = root[name]) section(n, name, job.*m, info);
    };
    Job::sections(read_section);
    if (auto n = root["tessellation"]) tessellation(n, job.tessellation);
    const YAML::Node parts = root["parts"];
    if (!parts) fail(root, "parts", "missing; a job needs at least one part");
    if (!parts.IsSequence()) fail(parts, "parts", "expected a list of parts, found " + kind(parts));
    if (parts.size() == 0) fail(parts, "parts", "the list is empty; a job needs at least one part");
    std::set<std::string> names;
    for (std::size_t i = 0; i < parts.size(); ++i) {
      PartSpec p = part(parts[i], "parts[" + std::to_string(i) + "]", job.tessellation);
      if (!names.insert(p.name).second) {
        fail(parts[i]["name"], "parts[" + std::to_string(i) + "].name",
             "'" + p.name + "' is used by an earlier part; names must be unique (they key the Q_r stream)");
      }
      job.parts.push_back(std::move(p));
    }
    // Cross-field checks with the field names of the file.
    auto validate_section = [&]<class T>(const char* name, T Job::*m, const FieldInfo&) {
      validate(root, name, [&] { (job.*m).validate(name); });
    };
    Job::sections(validate_section);
    return job;
  }

 private:
  [[noreturn]] void fail(const YAML::Node& node, const std::string& field, const std::string& what) const {
    std::string where = source_;
    if (node.IsDefined() && node.Mark().line >= 0) where += ":" + std::to_string(node.Mark().line + 1);
    throw InputError(where + ": " + field + ": " + what);
  }

  // An InputError from a settings validate() already names the field: add where it is.
  [[noreturn]] void rethrow_at(const YAML::Node& node, const InputError& e) const {
    std::string where = source_;
    if (node.IsDefined() && node.Mark().line >= 0) where += ":" + std::to_string(node.Mark().line + 1);
    throw InputError(where + ": " + e.what());
  }

  void validate(const YAML::Node& root, const std::string& key, const std::function<void()>& f) const {
    try {
      f();
    } catch (const InputError& e) {
      const YAML::Node n = root[key];
      std::string where = source_;
      if (n && n.Mark().line >= 0) where += ":" + std::to_string(n.Mark().line + 1);
      throw InputError(where + ": " + e.what());
    }
  }

  static std::string kind(const YAML::Node& n) {
    if (n.IsMap()) return "a mapping";
    if (n.IsSequence()) return "a list";
    if (n.IsNull()) return "nothing (null)";
    return "'" + n.Scalar() + "'";
  }

  void expect_map(const YAML::Node& n, const std::string& field) const {
    if (!n.IsMap()) fail(n, field, "expected a mapping of keys, found " + kind(n));
  }

  // Every key of `n` must be in `valid`.
  void keys(const YAML::Node& n, const std::string& prefix, const std::vector<std::string>& valid) const {
    for (auto it = n.begin(); it != n.end(); ++it) {
      if (!it->first.IsScalar()) fail(it->first, prefix.empty() ? "job" : prefix, "a key must be a plain name");
      const std::string k = it->first.Scalar();
      if (std::find(valid.begin(), valid.end(), k) != valid.end()) continue;
      std::string msg = "unknown key '" + k + "'";
      const std::string near = nearest_key(k, valid);
      if (!near.empty()) msg += "; did you mean '" + near + "'?";
      else {
        msg += "; valid keys here:";
        for (const auto& v : valid) msg += " " + v;
      }
      fail(it->first, prefix.empty() ? k : prefix + "." + k, msg);
    }
  }

  double number(const YAML::Node& n, const std::string& field, const char* unit) const {
    if (!n.IsScalar()) fail(n, field, std::string("expected a number (") + unit + "), found " + kind(n));
    const std::string& s = n.Scalar();
    double v = 0;
    const char* b = s.data();
    const char* e = s.data() + s.size();
    if (b != e && *b == '+') ++b;
    auto [p, ec] = std::from_chars(b, e, v);
    if (ec != std::errc() || p != e || s.empty()) {
      fail(n, field, std::string("expected a number (") + unit + "), found '" + s + "'");
    }
    if (!std::isfinite(v)) fail(n, field, "expected a finite number, found '" + s + "'");
    return v;
  }

  std::optional<double> optional_number(const YAML::Node& n, const std::string& field, const char* unit) const {
    if (!n || n.IsNull()) return std::nullopt;
    return number(n, field, unit);
  }

  long long integer(const YAML::Node& n, const std::string& field) const {
    if (!n.IsScalar()) fail(n, field, "expected a whole number, found " + kind(n));
    const std::string& s = n.Scalar();
    long long v = 0;
    auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    if (ec != std::errc() || p != s.data() + s.size() || s.empty()) {
      fail(n, field, "expected a whole number, found '" + s + "'");
    }
    return v;
  }

  std::string text(const YAML::Node& n, const std::string& field) const {
    if (!n.IsScalar()) fail(n, field, "expected a text value, found " + kind(n));
    return n.Scalar();
  }

  Vec3 vec3(const YAML::Node& n, const std::string& field, const char* unit) const {
    if (!n.IsSequence() || n.size() != 3) fail(n, field, std::string("expected [x, y, z] (") + unit + "), found " + kind(n));
    return {number(n[0], field + "[0]", unit), number(n[1], field + "[1]", unit), number(n[2], field + "[2]", unit)};
  }

  RangeSpec range(const YAML::Node& n, const std::string& field, const char* unit) const {
    expect_map(n, field);
    keys(n, field, {"from", "to", "step"});
    for (const char* k : {"from", "to", "step"}) {
      if (!n[k]) fail(n, field + "." + k, std::string("missing; a range needs from, to and step (") + unit + ")");
    }
    RangeSpec r{number(n["from"], field + ".from", unit), number(n["to"], field + ".to", unit),
                number(n["step"], field + ".step", unit)};
    try {
      r.validate(field);
    } catch (const InputError& e) {
      rethrow_at(n, e);
    }
    return r;
  }

  // A settings struct's mapping, read through its field list (core/fields.hpp): every key
  // must be one of its fields; a key not given keeps the default.
  template <Described S>
  void section(const YAML::Node& n, const std::string& field, S& s, const FieldInfo& info) const {
    if (info.null_is_default && n.IsNull()) return;
    expect_map(n, field);
    keys(n, field, file_keys<S>(""));
    fill(n, field, s);
  }

  // The keys a struct's mapping may hold: its fields' names (a dotted name's mapping once, or,
  // with `group`, the names inside that mapping), an inline struct's keys in their place.
  template <Described S>
  static std::vector<std::string> file_keys(const std::string& group) {
    std::vector<std::string> out;
    auto add = [&]<class T>(const char* name, T S::*, const FieldInfo& info) {
      if constexpr (Described<T>) {
        if (info.inline_in_file) {
          for (std::string& k : file_keys<T>(group)) out.push_back(std::move(k));
          return;
        }
      }
      const auto [g, key] = detail::split_field_name(name);
      const std::string k = group.empty() ? (g.empty() ? key : g) : (g == group ? key : "");
      if (!k.empty() && std::find(out.begin(), out.end(), k) == out.end()) out.push_back(k);
    };
    S::fields(add);
    return out;
  }

  template <Described S>
  void fill(const YAML::Node& n, const std::string& field, S& s) const {
    std::set<std::string> groups_checked;
    auto read = [&]<class T>(const char* name, T S::*m, const FieldInfo& info) {
      if constexpr (Described<T>) {
        if (info.inline_in_file) {
          fill(n, field, s.*m);
          return;
        }
      }
      const auto [group, key] = detail::split_field_name(name);
      if (group.empty()) {
        if (const YAML::Node x = n[key]) value(x, field + "." + key, s.*m, info);
        return;
      }
      const YAML::Node g = n[group];
      if (!g) return;
      const std::string gf = field + "." + group;
      if (groups_checked.insert(group).second) {
        expect_map(g, gf);
        keys(g, gf, file_keys<S>(group));
      }
      if (const YAML::Node x = g[key]) value(x, gf + "." + key, s.*m, info);
    };
    S::fields(read);
  }

  void value(const YAML::Node& n, const std::string& field, double& v, const FieldInfo& info) const {
    v = number(n, field, info.unit);
  }
  void value(const YAML::Node& n, const std::string& field, std::optional<double>& v, const FieldInfo& info) const {
    v = optional_number(n, field, info.unit);
  }
  void value(const YAML::Node& n, const std::string& field, std::optional<bool>& v, const FieldInfo&) const {
    if (n.IsNull()) {
      v.reset();
      return;
    }
    if (!n.IsScalar() || (n.Scalar() != "true" && n.Scalar() != "false")) {
      fail(n, field, "expected true, false or null (the method's default), found " + kind(n));
    }
    v = n.Scalar() == "true";
  }
  void value(const YAML::Node& n, const std::string& field, int& v, const FieldInfo& info) const {
    const long long k = integer(n, field);
    if (k < info.min || k > info.max) {
      fail(n, field, "expected " + std::to_string(info.min) + " to " + std::to_string(info.max) + ", found " +
                         std::to_string(k));
    }
    v = static_cast<int>(k);
  }
  void value(const YAML::Node& n, const std::string& field, std::uint64_t& v, const FieldInfo&) const {
    const long long k = integer(n, field);
    if (k < 0) fail(n, field, "expected a whole number ≥ 0, found " + std::to_string(k));
    v = static_cast<std::uint64_t>(k);
  }
  void value(const YAML::Node& n, const std::string& field, std::string& v, const FieldInfo& info) const {
    v = text(n, field);
    if (info.choices.empty() || std::find(info.choices.begin(), info.choices.end(), v) != info.choices.end()) return;
    fail(n, field, "expected " + expected_choices(info.choices) + ", found '" + v + "'");
  }
  void value(const YAML::Node& n, const std::string& field, RangeSpec& v, const FieldInfo& info) const {
    v = range(n, field, info.unit);
  }
  // A list of numbers, or a range {from, to, step} of them.
  void value(const YAML::Node& n, const std::string& field, std::vector<double>& v, const FieldInfo& info) const {
    const std::string unit = info.unit;
    v.clear();
    if (n.IsSequence()) {
      if (n.size() == 0) {
        fail(n, field, "the list is empty; expected at least one " + std::string(info.item) + " (" + unit + ")");
      }
      for (std::size_t i = 0; i < n.size(); ++i) v.push_back(number(n[i], field + "[" + std::to_string(i) + "]", info.unit));
    } else if (n.IsMap()) {
      v = range(n, field, info.unit).values();
    } else {
      fail(n, field, "expected a range {from, to, step} or a list of " + std::string(info.item) + "s (" + unit +
                         "), found " + kind(n));
    }
  }
  // A design parameter (issue 17 §1): one number, a list, or a range {from, to, step}; null
  // (empty: the field's default meaning) only where the field allows it (finger.d_1).
  void value(const YAML::Node& n, const std::string& field, ParamSpace& v, const FieldInfo& info) const {
    if (n.IsNull()) {
      v.values.clear();
      return;
    }
    if (n.IsScalar()) {
      v.values = {number(n, field, info.unit)};
      return;
    }
    value(n, field, v.values, info);
  }
  template <Described S>
  void value(const YAML::Node& n, const std::string& field, S& s, const FieldInfo& info) const {
    section(n, field, s, info);
  }

  void tessellation(const YAML::Node& n, ReadOptions& t) const {
    expect_map(n, "tessellation");
    keys(n, "tessellation", {"chordal_deflection", "angular_deflection"});
    if (n["chordal_deflection"]) t.chordal_deflection_mm = number(n["chordal_deflection"], "tessellation.chordal_deflection", "mm");
    if (n["angular_deflection"]) t.angular_deflection_rad = number(n["angular_deflection"], "tessellation.angular_deflection", "rad");
    if (!(t.chordal_deflection_mm > 0)) fail(n, "tessellation.chordal_deflection", "expected a length > 0 (mm)");
    if (!(t.angular_deflection_rad > 0)) fail(n, "tessellation.angular_deflection", "expected an angle > 0 (rad)");
  }

  PartSpec part(const YAML::Node& n, const std::string& field, const ReadOptions& tess) const {
    expect_map(n, field);
    keys(n, field, {"name", "file", "units", "scale", "up", "rotate_deg", "mass", "friction", "com"});
    PartSpec p;
    if (!n["name"]) fail(n, field + ".name", "missing; every part needs a name");
    p.name = text(n["name"], field + ".name");
    if (p.name.empty()) fail(n["name"], field + ".name", "expected a non-empty name");
    if (!n["file"]) fail(n, field + ".file", "missing; every part needs a file");
    const std::string file = text(n["file"], field + ".file");
    if (file.empty()) fail(n["file"], field + ".file", "expected a file path");
    p.file = fs::path(file).is_absolute() ? fs::path(file) : base_ / file;
    if (n["units"]) {
      try {
        p.load.units = parse_unit(text(n["units"], field + ".units"), field + ".units");
      } catch (const InputError& e) {
        rethrow_at(n["units"], e);
      }
      p.load.units_given = true;
    }
    if (n["scale"]) {
      p.load.scale = number(n["scale"], field + ".scale", "factor");
      if (!(p.load.scale > 0)) {
        fail(n["scale"], field + ".scale", "expected a factor > 0, found " + n["scale"].Scalar());
      }
    }
    if (n["up"]) {
      try {
        p.load.up = parse_up_axis(text(n["up"], field + ".up"), field + ".up");
      } catch (const InputError& e) {
        rethrow_at(n["up"], e);
      }
    }
    if (n["rotate_deg"]) p.load.rotate_deg = vec3(n["rotate_deg"], field + ".rotate_deg", "degrees");
    if (!n["mass"]) fail(n, field + ".mass", "missing; give the part's mass in g");
    p.mass_g = number(n["mass"], field + ".mass", "g");
    if (!(p.mass_g > 0)) fail(n["mass"], field + ".mass", "expected a mass > 0 (g), found " + n["mass"].Scalar());
    if (!(p.mass_g <= kMaxPartMassG)) {
      fail(n["mass"], field + ".mass",
           std::string("expected at most ") + kMaxPartMassText + ", found " + n["mass"].Scalar() + " g");
    }
    if (n["friction"]) p.friction = number(n["friction"], field + ".friction", "coefficient µ");
    if (!(p.friction > 0)) {
      fail(n["friction"], field + ".friction", "expected µ > 0, found " + n["friction"].Scalar());
    }
    if (!(p.friction <= kMaxFriction)) {
      fail(n["friction"], field + ".friction",
           std::string("expected µ ≤ ") + kMaxFrictionText + ", found " + n["friction"].Scalar());
    }
    if (n["com"] && !n["com"].IsNull()) p.load.com_file = vec3(n["com"], field + ".com", "file units");
    p.load.read = tess;
    return p;
  }

  std::string source_;
  fs::path base_;
};

}  // namespace

void Job::validate() const {
  auto validate_section = [&]<class T>(const char* name, T Job::*m, const FieldInfo&) { (this->*m).validate(name); };
  Job::sections(validate_section);
  auto g = [](double v) {
    std::ostringstream ss;
    ss << v;
    return ss.str();
  };
  if (method == Method::paper && quality.weights.hold.value_or(0.0) != 0) {
    throw InputError("quality.weights.hold: Q_hold is method physical's measure (SPEC §11.3); under method: paper "
                     "(SPEC §§1-9 exactly) it must be 0, found " + g(*quality.weights.hold));
  }
  if (method == Method::paper &&
      std::find(finger.tips_1.values.begin(), finger.tips_1.values.end(), 2.0) != finger.tips_1.values.end()) {
    throw InputError("finger.tips_1: two tips on finger 1 (four contacts) need method: physical; method: paper is "
                     "SPEC §§1-9 exactly, whose grasp has three contacts and whose finger-base check (§5.2) one tip on "
                     "finger 1");
  }
  if (optimiser.nlopt() && finger.d_f.size() < 2 && finger.offset.values.size() < 2 &&
      finger.tip_depth.values.size() < 2 && finger.d_1.values.size() < 2) {
    throw InputError("optimiser.method: nlopt searches the parameters given more than one value between their "
                     "smallest and largest, but finger.d_f, offset, tip_depth and d_1 each have one value; give one of "
                     "them a range or use method: grid");
  }
  if (parts.empty()) throw InputError("parts: a job needs at least one part");
  std::set<std::string> names;
  for (std::size_t i = 0; i < parts.size(); ++i) {
    const std::string f = "parts[" + std::to_string(i) + "]";
    if (parts[i].name.empty()) throw InputError(f + ".name: expected a non-empty name");
    if (!names.insert(parts[i].name).second) throw InputError(f + ".name: '" + parts[i].name + "' is not unique");
    if (!(parts[i].mass_g > 0)) throw InputError(f + ".mass: expected a mass > 0 (g)");
    if (!(parts[i].mass_g <= kMaxPartMassG)) {
      throw InputError(f + ".mass: expected at most " + kMaxPartMassText + ", found " + g(parts[i].mass_g) + " g");
    }
    if (!(parts[i].friction > 0)) throw InputError(f + ".friction: expected µ > 0");
    if (!(parts[i].friction <= kMaxFriction)) {
      throw InputError(f + ".friction: expected µ ≤ " + kMaxFrictionText + ", found " + g(parts[i].friction));
    }
  }
}

Job parse_job(std::string_view yaml, const std::string& source, const fs::path& base_dir) {
  YAML::Node root;
  try {
    root = YAML::Load(std::string(yaml));
  } catch (const YAML::Exception& e) {
    throw InputError(source + ":" + std::to_string(e.mark.line + 1) + ": not valid YAML: " + e.msg);
  }
  Job job = Reader(source, base_dir).read(root);
  job.path = source;
  return job;
}

Job read_job(const fs::path& path) {
  const std::string text = read_file(path, "a job file (YAML)");
  // Part files resolve to absolute paths, so that the run's settings name them from any
  // working folder (validate, report; issue 13 defect 1).
  Job job = parse_job(text, path.string(), fs::absolute(path).parent_path().lexically_normal());
  job.path = path;
  return job;
}

std::string default_job_yaml() {
  return R"(# fingerforge design job: every key with its default (SPEC). Units: mm, g, rad.
method: physical                            # physical (SPEC §11) | paper (SPEC §§1-9 exactly)
grasp_space:
  depth: 5                                  # mm below the part's top: the contact plane
  theta: {from: 0.0, to: 6.2, step: 0.1}    # rad, 'to' included
  y_o:   {from: -10, to: 10, step: 1}       # mm, lateral offset of the gripping axis
  theta_solve: null                         # move a pose whose finger-2 tips do not both touch to
                                            # where they do, within half a theta step; null: true
                                            # under physical, false under paper (docs/design.md)
finger:
  d_f: {from: 5, to: 33, step: 2}           # mm, tip spacing of finger 2; or a list [7, 11, 33]
  d_f_max: null                             # mm, the standard grasp's spacing; null: the largest d_f
  tip_depth: 3                              # h_t, mm; or a list or range: a design parameter
  offset: 0                                 # mm, finger 1's tips along the tip row from finger 2's
                                            # centre; a value, a list or a range (docs/design.md)
  tips_1: 1                                 # finger 1's tips: 1 (three contacts) or 2 (four); or [1, 2]
  d_1: null                                 # mm, finger 1's tip spacing with two tips; null: as d_f
  contact_tolerance: 0.1                    # tau, mm
  point_cloud_radius: 0.5                   # r_pc, mm (point-cloud parts)
  tip_radius: 1                             # mm, printable finger: half-cylinder tips (docs/fingers.md)
  tip_height: 4                             # mm, centred on the contact plane
  base_length: 44                           # mm, along the tip row
  base_width: 6                             # mm, plate behind the base face
  base_height: 47                           # mm, tips' bottom to the mount datum
  mount: franka                             # franka | flat
  flat: {plate_thickness: 6, plate_depth: 12, bolts_lateral: 2, bolts_depth: 1, bolt_pitch_lateral: 20,
         bolt_pitch_depth: 6, bolt_hole_diameter: 3.4, counterbore_diameter: 6.5, counterbore_depth: 3.5}
gripper:
  force: 70                                 # N per finger, the continuous grip force (Franka Hand)
  opening: {min: null, max: null}           # mm, jaw opening range; null: 0 and 80 under physical
                                            # (the Franka Hand's stroke), no stroke check under paper
  hand: {mass: 500, length: 140, width: 60,   # the robot model's hand (docs/robot-export.md): finger.mount flat's
         height: 60, finger_speed: 100,     # body (g, mm), flange to finger datum (mm), finger speed (mm/s);
         finger_density: 1.24}              # g/cm3, the printed fingers' masses (both mounts)
hold:                                       # physical: can the gripper hold the part? (SPEC §11.3)
  load: 5                                   # N along -z at the load point, besides the weight
quality:
  weights: {fc: 0.25, com: 0.25, r: 0.25, v: 0.25, hold: null}  # >= 0, summing to 1; hold: physical only;
                                            # null: 0.5 under physical, the four scaled by 0.5, 0 under paper
  robustness: {samples: 10, sigma_theta: 0.05, sigma_y: 0.5, alpha: 0.4,
               contact_check: null}         # perturbed poses must pass checks 1, 2, 3|11.2, 4 too
                                            # (SPEC §11.4); null: true under physical, false under paper
  seed: 0
  gravity: 9.81                             # m/s^2, for M_G
baseline:                                   # the Ferrari-Canny epsilon comparison
  cone_edges: 8
  torque_scale: null                        # mm; null: each part's standard-grasp radius
optimiser:                                  # how the design space is searched (docs/design.md)
  method: grid                              # grid (every design) | nlopt (NLopt over the ranges)
  algorithm: direct_l                       # nlopt's global algorithm: direct_l | crs2 | esch
  polish: bobyqa                            # then a local polish: bobyqa | neldermead | none
  max_evaluations: 400                      # nlopt: designs evaluated at most
  on_steps: null                            # nlopt: designs on the ranges' steps; false: anywhere (0.01 mm); null: true
  seed: 0                                   # nlopt: crs2's and esch's random stream
tessellation:                               # STEP/IGES import
  chordal_deflection: 0.05                  # mm
  angular_deflection: 0.1                   # rad
parts:
  - name: housing                           # unique in the job; it keys the Q_r stream
    file: parts/housing.step                # relative to the job file
    units: mm                               # for unitless formats (STL, OBJ, PLY, OFF)
    scale: 1                                # factor after units, before up (normalised meshes)
    up: +z                                  # the file axis that becomes +z
    rotate_deg: [0, 0, 0]                   # extrinsic X, then Y, then Z, after 'up'
    mass: 300                               # g
    friction: 0.6                           # mu > 0
    com: null                               # [x, y, z] in the file's frame and units; null: computed
)";
}

}  // namespace fingerforge
