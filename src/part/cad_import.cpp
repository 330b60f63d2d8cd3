// placeholder until the importer lands
#include "fingerforge/core/error.hpp"
#include "fingerforge/part/cad_import.hpp"
namespace fingerforge {
bool cad_import_available() { return true; }
RawGeometry read_step(const std::filesystem::path& p, const ReadOptions&) { throw InputError(p.string() + ": importer not built yet"); }
RawGeometry read_iges(const std::filesystem::path& p, const ReadOptions&) { throw InputError(p.string() + ": importer not built yet"); }
}
