// A part file loaded as a design run loads it (fingerforge::fingerforge, docs/part-model.md):
// units, up axis, validation, mass properties in the part's frame O. Prints the volume, the
// box extents and each warning, or the library's error and exit status 2 for a bad file.
//   part_summary FILE [UNITS]      UNITS: mm (default), cm, m, in
#include <cstdio>
#include <exception>
#include <string>

#include "fingerforge/core/error.hpp"
#include "fingerforge/core/version.hpp"
#include "fingerforge/part/part.hpp"

int main(int argc, char** argv) {
  using namespace fingerforge;
  if (argc < 2) {
    std::fprintf(stderr, "usage: part_summary FILE [UNITS]\n");
    return 2;
  }
  try {
    LoadOptions options;
    if (argc > 2) {
      options.units = parse_unit(argv[2]);
      options.units_given = true;
    }
    const Part part = load_part(argv[1], options);
    const Vec3 extents = part.bbox_O.max - part.bbox_O.min;
    std::printf("fingerforge %s\n", kVersion);
    std::printf("volume_mm3 %.6f\n", part.mass.volume);
    std::printf("extents_mm %.6f %.6f %.6f\n", extents.x(), extents.y(), extents.z());
    std::printf("triangles %zu\n", part.mesh_O.triangles.size());
    for (const Warning& w : part.warnings) std::printf("warning %s: %s\n", w.code.c_str(), w.message.c_str());
    return 0;
  } catch (const InputError& e) {
    std::fprintf(stderr, "part_summary: %s\n", e.what());
    return 2;
  }
}
