#pragma once
// Private: the PNG preview of a finger pair, drawn with Cairo (OpenCASCADE 7.6 renders
// only through GLX, so there is no headless OCCT view).
#include <array>
#include <filesystem>

#include "fingerforge/cad/finger.hpp"

namespace fingerforge::detail {

// Shaded views of both fingers' meshes (frame F), the contact points in red, and a plan
// of the pair at the contact plane with d_f and h_t dimensioned. InputError naming the
// path when the PNG cannot be written.
void draw_finger_preview(const FingerDesign& design, const std::array<TriangleMesh, kFingerCount>& meshes_F,
                         const std::filesystem::path& png);

}  // namespace fingerforge::detail
