#pragma once
// Mesh validation and the repairs that are safe (SPEC §1, issue 2 item 9): merge
// coincident vertices, drop degenerate and duplicate faces, fix a mesh whose faces are
// all inverted; detect open boundaries, non-manifold edges and inconsistent winding.
#include <cstddef>

#include "fingerforge/core/warnings.hpp"
#include "fingerforge/part/mesh.hpp"

namespace fingerforge {

struct ValidationReport {
  std::size_t input_vertices = 0;
  std::size_t input_triangles = 0;
  std::size_t merged_vertices = 0;      // vertices removed by welding coincident ones
  std::size_t degenerate_faces = 0;     // dropped: repeated vertex or zero area
  std::size_t duplicate_faces = 0;      // dropped: same three vertices as another face
  std::size_t boundary_edges = 0;       // edges used by one face only
  std::size_t nonmanifold_edges = 0;    // edges used by more than two faces
  std::size_t inconsistent_edges = 0;   // edges used twice in the same direction
  std::size_t unbalanced_edges = 0;     // edges not used as often a→b as b→a
  std::size_t shells = 0;               // edge-connected components
  bool inverted_fixed = false;          // all faces were reversed (negative volume)
  double weld_tolerance_mm = 0.0;

  // Closed and consistently oriented as a surface: the volume integral is exact.
  [[nodiscard]] bool volume_trustworthy() const { return unbalanced_edges == 0; }
};

struct CleanOptions {
  // Vertices closer than this are merged. 0: exact equality only. Negative: relative,
  // |value| × the diagonal of the mesh's box.
  double weld_tolerance = -1e-9;
};

// Repairs `mesh` in place and reports what it found and did. Never throws; whether the
// result is usable is decided by the caller from the report (see load_part).
ValidationReport clean_mesh(TriangleMesh& mesh, const CleanOptions& options, Warnings& warnings);

}  // namespace fingerforge
