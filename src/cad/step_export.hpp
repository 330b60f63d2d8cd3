#pragma once
// Private: reproducible STEP export of an OpenCASCADE shape (demo parts now, finger
// solids later).
#include <TopoDS_Shape.hxx>
#include <filesystem>
#include <string>

namespace fingerforge::detail {

struct StepHeader {
  std::string product_name;   // PRODUCT name in the data section
  std::string description;    // FILE_DESCRIPTION
};

// AP214 (AUTOMOTIVE_DESIGN), millimetres, with a fixed FILE_NAME timestamp, author,
// organisation and originating system, so the same shape gives the same bytes.
// InputError naming the path when the file cannot be written.
void write_step_reproducible(const TopoDS_Shape& shape, const std::filesystem::path& path, const StepHeader& header);

}  // namespace fingerforge::detail
