#pragma once
// STEP and IGES import with OpenCASCADE (SPEC §1): every solid of the file in its placed
// position, tessellated at a chordal and angular deflection; faces sewn into a solid
// where the file has only surfaces (with a warning saying so). Units come from the
// file and are converted to mm. Available when built with OpenCASCADE.
#include <filesystem>

#include "fingerforge/part/readers.hpp"

namespace fingerforge {

[[nodiscard]] bool cad_import_available();

[[nodiscard]] RawGeometry read_step(const std::filesystem::path& path, const ReadOptions& options);
[[nodiscard]] RawGeometry read_iges(const std::filesystem::path& path, const ReadOptions& options);

}  // namespace fingerforge
