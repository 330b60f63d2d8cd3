// Built without OpenCASCADE: STEP and IGES cannot be read, and say so.
#include "fingerforge/core/error.hpp"
#include "fingerforge/part/cad_import.hpp"

namespace fingerforge {

bool cad_import_available() { return false; }

static RawGeometry unavailable(const std::filesystem::path& path) {
  throw InputError(path.string() + ": this fingerforge was built without OpenCASCADE, so STEP and IGES "
                   "files cannot be read; install libocct-*-dev and rebuild, or export the part as STL");
}
RawGeometry read_step(const std::filesystem::path& path, const ReadOptions&) { return unavailable(path); }
RawGeometry read_iges(const std::filesystem::path& path, const ReadOptions&) { return unavailable(path); }

}  // namespace fingerforge
