// placeholder until the reader lands
#include "fingerforge/core/error.hpp"
#include "fingerforge/part/readers.hpp"
namespace fingerforge {
RawGeometry read_3mf(const std::filesystem::path& p) { throw InputError(p.string() + ": reader not built yet"); }
}
