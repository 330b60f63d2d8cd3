#pragma once
// What the cad module's manifests share (the demo parts' manifest.json, the fingers'
// fingers.json): the tessellation they were meshed with, and how the file is written.
#include <filesystem>
#include <nlohmann/json.hpp>

#include "fingerforge/core/io.hpp"
#include "fingerforge/part/readers.hpp"

namespace fingerforge::cad_detail {

inline nlohmann::ordered_json tessellation_json(const ReadOptions& tess) {
  return {{"chordal_deflection_mm", tess.chordal_deflection_mm}, {"angular_deflection_rad", tess.angular_deflection_rad}};
}

// Indented by two, with a final newline; InputError naming the path when it cannot be written.
inline void write_manifest(const std::filesystem::path& path, const nlohmann::ordered_json& manifest) {
  write_file(path, manifest.dump(2) + "\n");
}

}  // namespace fingerforge::cad_detail
