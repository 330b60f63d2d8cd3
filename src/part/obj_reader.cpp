// placeholder until the reader lands
#include "fingerforge/core/error.hpp"
#include "fingerforge/part/readers.hpp"
namespace fingerforge {
RawGeometry parse_obj(std::string_view, const std::string& source) { throw InputError(source + ": reader not built yet"); }
}
