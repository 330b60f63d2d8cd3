// The fingertip design of SPEC §2 built from the job's settings (fingerforge/core/finger_shape.hpp).
#include "fingerforge/core/finger_shape.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>
#include <string>

#include "fingerforge/core/error.hpp"
#include "fingerforge/core/rules.hpp"

namespace fingerforge {

const char* mount_name(FingerMount mount) {
  switch (mount) {
    case FingerMount::franka:
      return "franka";
    case FingerMount::flat:
      return "flat";
  }
  return "?";
}

std::optional<FingerMount> parse_mount(std::string_view name) {
  if (name == "franka") return FingerMount::franka;
  if (name == "flat") return FingerMount::flat;
  return std::nullopt;
}

TipRows three_contact_tips(double d_f, double h_t) {
  return {{{Tip{0.0, h_t}}, {Tip{d_f / 2, h_t}, Tip{-d_f / 2, h_t}}}};
}

TipRows design_tips(const Design& d) {
  TipRows t = three_contact_tips(d.d_f, d.tip_depth);
  if (d.tips_1 == 2) t[0] = {Tip{d.offset + d.d_1 / 2, d.tip_depth}, Tip{d.offset - d.d_1 / 2, d.tip_depth}};
  else t[0] = {Tip{d.offset, d.tip_depth}};
  return t;
}

std::vector<Design> design_space(const FingerSettings& finger) {
  std::vector<Design> out;
  for (const double t1 : finger.tips_1.values) {
    const int tips_1 = static_cast<int>(t1);
    // d_1 applies to finger 1 with two tips only; null: each design's own d_f (NaN marks it here).
    const std::vector<double> d_1s =
        tips_1 == 2 ? (finger.d_1.values.empty() ? std::vector<double>{std::nan("")} : finger.d_1.values)
                    : std::vector<double>{0.0};
    for (const double d_1 : d_1s) {
      for (const double offset : finger.offset.values) {
        for (const double h_t : finger.tip_depth.values) {
          for (const double d_f : finger.d_f) {
            out.push_back(Design{d_f, offset, tips_1, std::isnan(d_1) ? d_f : d_1, h_t});
          }
        }
      }
    }
  }
  return out;
}

double design_space_size(const FingerSettings& finger) {
  double n = 0;
  for (const double t1 : finger.tips_1.values) {
    const double d_1s = t1 == 2 && !finger.d_1.values.empty() ? static_cast<double>(finger.d_1.values.size()) : 1.0;
    n += d_1s * static_cast<double>(finger.offset.values.size()) * static_cast<double>(finger.tip_depth.values.size()) *
         static_cast<double>(finger.d_f.size());
  }
  return n;
}

bool design_precedes(const Design& a, const Design& b) {
  if (a.tips_1 != b.tips_1) return a.tips_1 < b.tips_1;
  if (a.d_f != b.d_f) return a.d_f < b.d_f;
  if (std::abs(a.offset) != std::abs(b.offset)) return std::abs(a.offset) < std::abs(b.offset);
  if (a.offset != b.offset) return a.offset < b.offset;
  if (a.tip_depth != b.tip_depth) return a.tip_depth < b.tip_depth;
  return a.d_1 < b.d_1;
}

std::string design_key(const Design& d, const FingerSettings& finger) {
  const bool h = !finger.tip_depth.single();
  if (d.paper_layout() && !h) return "";
  std::string k = "o=" + std::to_string(quantize6(d.offset)) + ";t=" + std::to_string(d.tips_1);
  if (d.tips_1 == 2) k += ";d1=" + std::to_string(quantize6(d.d_1));
  if (h) k += ";h=" + std::to_string(quantize6(d.tip_depth));
  return k;
}

std::string stem_number(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%g", v);
  std::string t = b;
  for (char& c : t) {
    if (c == '.') c = 'p';
    if (c == '-') c = 'm';
  }
  return t;
}

std::string design_stem(const Design& d, const FingerSettings& finger) {
  const auto g = stem_number;
  std::string s = "df" + g(d.d_f);
  if (!finger.beyond_d_f()) return s;
  s += "_o" + g(d.offset) + "_t" + std::to_string(d.tips_1);
  if (d.tips_1 == 2) s += "_d" + g(d.d_1);
  if (!finger.tip_depth.single()) s += "_h" + g(d.tip_depth);
  return s;
}

std::string design_label(const Design& d, const FingerSettings& finger) {
  auto g = [](double v) {
    std::ostringstream ss;
    ss << v;
    return ss.str();
  };
  std::string s = "d_f = " + g(d.d_f) + " mm";
  if (!finger.beyond_d_f()) return s;
  if (!finger.offset.single() || d.offset != 0.0) s += ", offset = " + g(d.offset) + " mm";
  if (d.tips_1 == 2) s += ", finger 1 with 2 tips at d_1 = " + g(d.d_1) + " mm";
  else if (!finger.tips_1.single()) s += ", finger 1 with 1 tip";
  if (!finger.tip_depth.single()) s += ", h_t = " + g(d.tip_depth) + " mm";
  return s;
}

const std::vector<Tip>& FingerShape::finger_tips(int finger) const {
  FF_ASSERT(finger == 1 || finger == 2, "a finger is 1 or 2");
  return tips[static_cast<std::size_t>(finger - 1)];
}

std::vector<double> FingerShape::tip_offsets_F(int finger) const {
  std::vector<double> u;
  for (const Tip& t : finger_tips(finger)) u.push_back(finger == 1 ? t.offset : -t.offset);
  return u;
}

FingerShape with_three_contacts(FingerShape shape, double d_f) {
  shape.d_f = d_f;
  shape.tips = three_contact_tips(d_f, shape.tip_depth);
  return shape;
}

FingerShape finger_shape(const FingerSettings& finger, double d_f) { return finger_shape(finger, design_of(finger, d_f)); }

Design design_of(const FingerSettings& finger, double d_f) {
  Design d;
  d.d_f = d_f;
  d.offset = finger.offset.values.empty() ? 0.0 : finger.offset.front();
  d.tips_1 = finger.tips_1.values.empty() ? 1 : static_cast<int>(finger.tips_1.front());
  if (d.tips_1 == 2) d.d_1 = finger.d_1.values.empty() ? d_f : finger.d_1.front();
  d.tip_depth = finger.tip_depth.values.empty() ? 3.0 : finger.tip_depth.front();
  return d;
}

FingerShape finger_shape(const FingerSettings& finger, const Design& d) {
  const FingerShapeSettings& sh = finger.shape;
  FingerShape s;
  s.tip_depth = d.tip_depth;
  s.tip_radius = sh.tip_radius;
  s.tip_height = sh.tip_height;
  s.base_length = sh.base_length;
  s.base_width = sh.base_width;
  s.base_height = sh.base_height;
  const auto mount = parse_mount(sh.mount);
  if (!mount) throw InputError("finger.mount: expected 'franka' or 'flat', found '" + sh.mount + "'");
  s.mount = *mount;
  s.flat = sh.flat;
  s.d_f = d.d_f;
  s.tips = design_tips(d);
  return s;
}

}  // namespace fingerforge
