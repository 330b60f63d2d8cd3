#pragma once
// Private: the OpenCASCADE solids of the demo parts (see fingerforge/cad/demo_parts.hpp
// and docs/demo-parts.md). OCCT types stay out of include/.
#include <TopoDS_Shape.hxx>
#include <string>

namespace fingerforge::detail {

// The exact solid of a demo part, in its file frame (mm, +z up). Precondition: `name`
// is one of demo_part_names(); the result is one valid solid.
[[nodiscard]] TopoDS_Shape make_demo_shape(const std::string& name);

}  // namespace fingerforge::detail
