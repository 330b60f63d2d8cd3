// Units and the orientation step before framing (SPEC §1).
#include <cmath>

#include "fingerforge/core/error.hpp"
#include "fingerforge/part/part.hpp"

namespace fingerforge {

double mm_per_unit(LengthUnit u) {
  switch (u) {
    case LengthUnit::mm: return 1.0;
    case LengthUnit::cm: return 10.0;
    case LengthUnit::m: return 1000.0;
    case LengthUnit::in: return 25.4;
  }
  return 1.0;
}

const char* unit_name(LengthUnit u) {
  switch (u) {
    case LengthUnit::mm: return "mm";
    case LengthUnit::cm: return "cm";
    case LengthUnit::m: return "m";
    case LengthUnit::in: return "in";
  }
  return "?";
}

LengthUnit parse_unit(const std::string& text, const std::string& field) {
  if (text == "mm") return LengthUnit::mm;
  if (text == "cm") return LengthUnit::cm;
  if (text == "m") return LengthUnit::m;
  if (text == "in") return LengthUnit::in;
  throw InputError(field + ": expected one of mm, cm, m, in; found '" + text + "'");
}

UpAxis parse_up_axis(const std::string& text, const std::string& field) {
  if (text == "+x" || text == "x") return UpAxis::pos_x;
  if (text == "-x") return UpAxis::neg_x;
  if (text == "+y" || text == "y") return UpAxis::pos_y;
  if (text == "-y") return UpAxis::neg_y;
  if (text == "+z" || text == "z") return UpAxis::pos_z;
  if (text == "-z") return UpAxis::neg_z;
  throw InputError(field + ": expected one of +x, -x, +y, -y, +z, -z; found '" + text + "'");
}

const char* up_axis_name(UpAxis a) {
  switch (a) {
    case UpAxis::pos_x: return "+x";
    case UpAxis::neg_x: return "-x";
    case UpAxis::pos_y: return "+y";
    case UpAxis::neg_y: return "-y";
    case UpAxis::pos_z: return "+z";
    case UpAxis::neg_z: return "-z";
  }
  return "?";
}

// Exact quarter-turn matrices (no trigonometric rounding) for the fixed rotations.
static Mat3 rx(int quarter_turns) {
  const int q = ((quarter_turns % 4) + 4) % 4;
  const double c = q == 0 ? 1 : q == 2 ? -1 : 0;
  const double s = q == 1 ? 1 : q == 3 ? -1 : 0;
  Mat3 m;
  m << 1, 0, 0, 0, c, -s, 0, s, c;
  return m;
}

static Mat3 ry(int quarter_turns) {
  const int q = ((quarter_turns % 4) + 4) % 4;
  const double c = q == 0 ? 1 : q == 2 ? -1 : 0;
  const double s = q == 1 ? 1 : q == 3 ? -1 : 0;
  Mat3 m;
  m << c, 0, s, 0, 1, 0, -s, 0, c;
  return m;
}

Mat3 up_rotation(UpAxis a) {
  switch (a) {
    case UpAxis::pos_z: return Mat3::Identity();
    case UpAxis::neg_z: return rx(2);   // Rx(180°)
    case UpAxis::pos_x: return ry(-1);  // Ry(−90°): +x → +z
    case UpAxis::neg_x: return ry(1);   // Ry(+90°): −x → +z
    case UpAxis::pos_y: return rx(1);   // Rx(+90°): +y → +z
    case UpAxis::neg_y: return rx(-1);  // Rx(−90°): −y → +z
  }
  return Mat3::Identity();
}

// A rotation about one axis by `deg`, exact for multiples of 90°.
static void cos_sin_deg(double deg, double& c, double& s) {
  const double q = deg / 90.0;
  if (q == std::round(q)) {
    const int k = ((static_cast<int>(std::fmod(q, 4.0)) % 4) + 4) % 4;
    c = k == 0 ? 1 : k == 2 ? -1 : 0;
    s = k == 1 ? 1 : k == 3 ? -1 : 0;
    return;
  }
  const double r = deg * M_PI / 180.0;
  c = std::cos(r);
  s = std::sin(r);
}

Mat3 rotation_from_degrees(const Vec3& rxyz_deg) {
  double c, s;
  cos_sin_deg(rxyz_deg.x(), c, s);
  Mat3 mx;
  mx << 1, 0, 0, 0, c, -s, 0, s, c;
  cos_sin_deg(rxyz_deg.y(), c, s);
  Mat3 my;
  my << c, 0, s, 0, 1, 0, -s, 0, c;
  cos_sin_deg(rxyz_deg.z(), c, s);
  Mat3 mz;
  mz << c, -s, 0, s, c, 0, 0, 0, 1;
  return mz * my * mx;
}

}  // namespace fingerforge
