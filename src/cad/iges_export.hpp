#pragma once
// Private: a demo part written as IGES trimmed surfaces only (entity 144, no solid), the
// form most real IGES files take. Used by the tests of the importer's sewing path; no
// OCCT types here, so tests can include it.
#include <filesystem>
#include <string>

namespace fingerforge::detail {

// Writes the faces of demo part `name` (mm). With drop_top_face the flat top face is
// left out, so the surfaces cannot close. InputError when the file cannot be written.
void write_demo_part_iges_surfaces(const std::string& name, const std::filesystem::path& path,
                                   bool drop_top_face = false);

}  // namespace fingerforge::detail
