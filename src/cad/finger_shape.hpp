#pragma once
// Private: the OpenCASCADE solids of the fingers (see fingerforge/cad/finger.hpp and
// docs/fingers.md). OCCT types stay out of include/.
#include <TopoDS_Shape.hxx>

#include "fingerforge/cad/finger.hpp"

namespace fingerforge::detail {

// The Franka Hand finger interface, in frame F (mm), from the public franka_description
// package (franka_ros, robots/common/franka_hand.xacro) and the stock finger mesh; see
// docs/fingers.md for which figures are published and which are estimated. The stock
// finger's frame has its origin on the finger's contact plane (y = 0 is the gripping
// face at zero opening), y pointing away from the object and z pointing down from the
// hand; here x_F = −y, z_F = datum − z.
inline constexpr double kFrankaBlockWidth = 22.0;       // lateral, "screw mount" box
inline constexpr double kFrankaBlockFront = 11.0;       // behind the contact plane (y from 11 …)
inline constexpr double kFrankaBlockBack = 26.0;        // (… to 26 mm)
inline constexpr double kFrankaBlockHeight = 21.0;      // below the datum (z 1 … 21 mm, closed to 0)
inline constexpr double kFrankaScrewLateral = 6.0;      // ± mm, the stock finger's two screw seats
inline constexpr double kFrankaScrewBelowDatum = 12.0;  // mm
inline constexpr double kFrankaScrewSeat = 17.4;        // mm behind the contact plane: the head's seat
inline constexpr double kFrankaScrewHole = 3.4;         // mm, M3 clearance (estimated screw size)
inline constexpr double kFrankaCounterbore = 8.0;       // mm, the stock seat's diameter
// The base face must stay in front of the mount block.
inline constexpr double kFrankaMaxTipDepth = kFrankaBlockFront;
static_assert(kFrankaMaxTipDepth == kFrankaTipDepthLimit, "the job's h_t limit is the CAD's");

// The exact solid of finger 1 or 2 in frame F. Precondition: design.validate() passed.
// InputError when OpenCASCADE cannot build it (naming the finger).
[[nodiscard]] TopoDS_Shape make_finger_shape(const FingerDesign& design, int finger);

}  // namespace fingerforge::detail
