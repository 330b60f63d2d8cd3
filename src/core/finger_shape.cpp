// The fingertip design of SPEC §2 built from the job's settings (fingerforge/core/finger_shape.hpp).
#include "fingerforge/core/finger_shape.hpp"

#include <string>

#include "fingerforge/core/error.hpp"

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

FingerShape finger_shape(const FingerSettings& finger, double d_f) {
  const FingerShapeSettings& sh = finger.shape;
  FingerShape s;
  s.tip_depth = finger.tip_depth;
  s.tip_radius = sh.tip_radius;
  s.tip_height = sh.tip_height;
  s.base_length = sh.base_length;
  s.base_width = sh.base_width;
  s.base_height = sh.base_height;
  const auto mount = parse_mount(sh.mount);
  if (!mount) throw InputError("finger.mount: expected 'franka' or 'flat', found '" + sh.mount + "'");
  s.mount = *mount;
  s.flat = sh.flat;
  return with_three_contacts(s, d_f);
}

}  // namespace fingerforge
