// Mesh validation and safe repairs (SPEC §1; issue 2 item 9).
#include "fingerforge/part/validation.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <string>
#include <unordered_map>

#include "fingerforge/core/text.hpp"
#include "fingerforge/part/mass_properties.hpp"

namespace fingerforge {

namespace {

struct CellKey {
  std::int64_t x, y, z;
  bool operator==(const CellKey&) const = default;
};
struct CellHash {
  std::size_t operator()(const CellKey& k) const {
    std::uint64_t h = static_cast<std::uint64_t>(k.x) * 0x9E3779B97F4A7C15ull;
    h ^= static_cast<std::uint64_t>(k.y) * 0xC2B2AE3D27D4EB4Full + (h << 6) + (h >> 2);
    h ^= static_cast<std::uint64_t>(k.z) * 0x165667B19E3779F9ull + (h << 6) + (h >> 2);
    return static_cast<std::size_t>(h);
  }
};

// Merges vertices within `tol` of an earlier kept vertex (first come, first kept, so the
// result does not depend on hashing). Returns old index → new index.
std::vector<std::uint32_t> weld(std::vector<Vec3>& vertices, double tol) {
  std::vector<std::uint32_t> remap(vertices.size());
  std::vector<Vec3> kept;
  kept.reserve(vertices.size());
  const double cell = tol > 0 ? tol : 1.0;
  const bool exact = !(tol > 0);
  std::unordered_map<CellKey, std::vector<std::uint32_t>, CellHash> grid;
  grid.reserve(vertices.size());
  auto key_of = [&](const Vec3& p) {
    if (exact) {
      // Exact equality: hash the bit patterns through the coordinates themselves.
      return CellKey{static_cast<std::int64_t>(std::hash<double>{}(p.x())),
                     static_cast<std::int64_t>(std::hash<double>{}(p.y())),
                     static_cast<std::int64_t>(std::hash<double>{}(p.z()))};
    }
    return CellKey{static_cast<std::int64_t>(std::floor(p.x() / cell)),
                   static_cast<std::int64_t>(std::floor(p.y() / cell)),
                   static_cast<std::int64_t>(std::floor(p.z() / cell))};
  };
  for (std::size_t i = 0; i < vertices.size(); ++i) {
    const Vec3& p = vertices[i];
    const CellKey k = key_of(p);
    std::int64_t found = -1;
    if (exact) {
      auto it = grid.find(k);
      if (it != grid.end()) {
        for (std::uint32_t j : it->second) {
          if (kept[j] == p) {
            found = j;
            break;
          }
        }
      }
    } else {
      for (int dx = -1; dx <= 1 && found < 0; ++dx) {
        for (int dy = -1; dy <= 1 && found < 0; ++dy) {
          for (int dz = -1; dz <= 1 && found < 0; ++dz) {
            auto it = grid.find(CellKey{k.x + dx, k.y + dy, k.z + dz});
            if (it == grid.end()) continue;
            for (std::uint32_t j : it->second) {
              if ((kept[j] - p).norm() <= tol) {
                found = j;
                break;
              }
            }
          }
        }
      }
    }
    if (found < 0) {
      found = static_cast<std::int64_t>(kept.size());
      kept.push_back(p);
      grid[k].push_back(static_cast<std::uint32_t>(found));
    }
    remap[i] = static_cast<std::uint32_t>(found);
  }
  vertices = std::move(kept);
  return remap;
}

std::uint64_t edge_key(std::uint32_t a, std::uint32_t b) {
  return (static_cast<std::uint64_t>(a) << 32) | b;
}

// 1. Merges coincident vertices within the weld tolerance (options.weld_tolerance: mm, or
// when negative a fraction of the box diagonal) and renumbers the faces.
void merge_vertices(TriangleMesh& mesh, const CleanOptions& options, ValidationReport& r) {
  const Box3 box = bounding_box(mesh.vertices);
  const double diag = box.extents().norm();
  double tol = options.weld_tolerance;
  if (tol < 0) tol = -tol * diag;
  // A cell index beyond ±2^53 would lose integers, and a tolerance that is not finite (a box
  // too large for a double) has no cells at all: fall back to exact equality. The test is
  // written so that a NaN ratio (inf / inf) falls back too (fuzzing found the cast of a NaN
  // cell coordinate to an integer).
  const double far = std::max(box.min.cwiseAbs().maxCoeff(), box.max.cwiseAbs().maxCoeff());
  if (!std::isfinite(tol) || (tol > 0 && !(far / tol <= 1e15))) tol = 0.0;
  r.weld_tolerance_mm = tol;
  const std::size_t before = mesh.vertices.size();
  const std::vector<std::uint32_t> remap = weld(mesh.vertices, tol);
  r.merged_vertices = before - mesh.vertices.size();
  for (Triangle& t : mesh.triangles) {
    for (auto& i : t) i = remap[i];
  }
}

// 2. Degenerate faces. A face with a repeated vertex is dropped before the edge check (its
// two remaining edges cancel). A zero-area face with three distinct vertices contributes
// no volume but does close the surface, so it takes part in the edge check and is dropped
// afterwards: it is returned.
std::vector<Triangle> drop_degenerate_faces(TriangleMesh& mesh, ValidationReport& r) {
  std::vector<Triangle> zero_area;
  std::vector<Triangle> kept;
  kept.reserve(mesh.triangles.size());
  for (const Triangle& t : mesh.triangles) {
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) {
      ++r.degenerate_faces;
      continue;
    }
    const Vec3& a = mesh.vertices[t[0]];
    const Vec3& b = mesh.vertices[t[1]];
    const Vec3& c = mesh.vertices[t[2]];
    const double longest2 = std::max({(b - a).squaredNorm(), (c - b).squaredNorm(), (a - c).squaredNorm()});
    if ((b - a).cross(c - a).norm() <= 1e-12 * longest2) {
      ++r.degenerate_faces;
      zero_area.push_back(t);
      continue;
    }
    kept.push_back(t);
  }
  mesh.triangles = std::move(kept);
  return zero_area;
}

// 3. Duplicate faces: the same three vertices. Same winding: keep the first. Opposite
// winding: an internal double wall; the pair cancels and both go.
void drop_duplicate_faces(TriangleMesh& mesh, ValidationReport& r) {
  struct Entry {
    std::array<std::uint32_t, 3> sorted;
    bool parity;  // winding relative to the sorted order
    std::size_t index;
  };
  std::vector<Entry> entries;
  entries.reserve(mesh.triangles.size());
  for (std::size_t i = 0; i < mesh.triangles.size(); ++i) {
    const Triangle& t = mesh.triangles[i];
    // Rotate so the smallest index comes first; the winding is then (s0, x, y).
    int m = 0;
    if (t[1] < t[m]) m = 1;
    if (t[2] < t[m]) m = 2;
    const std::uint32_t s0 = t[m], s1 = t[(m + 1) % 3], s2 = t[(m + 2) % 3];
    Entry e;
    e.parity = s1 < s2;
    e.sorted = {s0, std::min(s1, s2), std::max(s1, s2)};
    e.index = i;
    entries.push_back(e);
  }
  std::sort(entries.begin(), entries.end(), [](const Entry& x, const Entry& y) {
    return x.sorted != y.sorted ? x.sorted < y.sorted : x.index < y.index;
  });
  std::vector<char> drop(mesh.triangles.size(), 0);
  for (std::size_t i = 0; i < entries.size();) {
    std::size_t j = i;
    while (j < entries.size() && entries[j].sorted == entries[i].sorted) ++j;
    if (j - i > 1) {
      // Net winding of the group decides what survives: one face of the majority
      // winding, or none when the windings cancel.
      long net = 0;
      for (std::size_t k = i; k < j; ++k) net += entries[k].parity ? 1 : -1;
      bool kept_one = false;
      for (std::size_t k = i; k < j; ++k) {
        const bool majority = net > 0 ? entries[k].parity : (net < 0 ? !entries[k].parity : false);
        if (majority && !kept_one) {
          kept_one = true;
        } else {
          drop[entries[k].index] = 1;
          ++r.duplicate_faces;
        }
      }
    }
    i = j;
  }
  std::vector<Triangle> kept;
  kept.reserve(mesh.triangles.size());
  for (std::size_t i = 0; i < mesh.triangles.size(); ++i) {
    if (!drop[i]) kept.push_back(mesh.triangles[i]);
  }
  mesh.triangles = std::move(kept);
}

// 4. Edge topology over the surviving faces plus the zero-area ones: boundary,
// non-manifold, inconsistently wound and unbalanced edges.
void count_edges(const TriangleMesh& mesh, const std::vector<Triangle>& zero_area, ValidationReport& r) {
  std::vector<std::uint64_t> directed;
  directed.reserve(3 * (mesh.triangles.size() + zero_area.size()));
  auto add = [&](const Triangle& t) {
    for (int k = 0; k < 3; ++k) directed.push_back(edge_key(t[k], t[(k + 1) % 3]));
  };
  for (const Triangle& t : mesh.triangles) add(t);
  for (const Triangle& t : zero_area) add(t);
  // Group by undirected edge: key (min, max) with a direction flag.
  std::vector<std::pair<std::uint64_t, bool>> und;
  und.reserve(directed.size());
  for (std::uint64_t e : directed) {
    const auto a = static_cast<std::uint32_t>(e >> 32), b = static_cast<std::uint32_t>(e & 0xffffffffu);
    und.emplace_back(edge_key(std::min(a, b), std::max(a, b)), a < b);
  }
  std::sort(und.begin(), und.end());
  for (std::size_t i = 0; i < und.size();) {
    std::size_t j = i;
    std::size_t fwd = 0, bwd = 0;
    while (j < und.size() && und[j].first == und[i].first) {
      (und[j].second ? fwd : bwd)++;
      ++j;
    }
    const std::size_t total = fwd + bwd;
    if (total == 1) ++r.boundary_edges;
    if (total > 2) ++r.nonmanifold_edges;
    if (total == 2 && fwd != 1) ++r.inconsistent_edges;
    if (fwd != bwd) ++r.unbalanced_edges;
    i = j;
  }
}

// 5. Drops unreferenced vertices (keeps the first-use order stable).
void drop_unreferenced_vertices(TriangleMesh& mesh) {
  std::vector<std::int64_t> newidx(mesh.vertices.size(), -1);
  std::vector<Vec3> verts;
  verts.reserve(mesh.vertices.size());
  for (Triangle& t : mesh.triangles) {
    for (auto& i : t) {
      if (newidx[i] < 0) {
        newidx[i] = static_cast<std::int64_t>(verts.size());
        verts.push_back(mesh.vertices[i]);
      }
      i = static_cast<std::uint32_t>(newidx[i]);
    }
  }
  mesh.vertices = std::move(verts);
}

// 6. Connected components (shells), by union-find over the faces' vertices.
void count_shells(const TriangleMesh& mesh, ValidationReport& r) {
  std::vector<std::uint32_t> parent(mesh.vertices.size());
  std::iota(parent.begin(), parent.end(), 0u);
  auto find = [&](std::uint32_t x) {
    while (parent[x] != x) {
      parent[x] = parent[parent[x]];
      x = parent[x];
    }
    return x;
  };
  for (const Triangle& t : mesh.triangles) {
    const std::uint32_t a = find(t[0]);
    parent[find(t[1])] = a;
    parent[find(t[2])] = a;
  }
  for (std::uint32_t i = 0; i < parent.size(); ++i) {
    if (find(i) == i) ++r.shells;
  }
}

// 7. A closed mesh whose faces are all inverted has negative volume: reverse them.
void fix_inverted(TriangleMesh& mesh, ValidationReport& r) {
  if (r.volume_trustworthy() && !mesh.triangles.empty() && mass_properties(mesh).volume < 0) {
    for (Triangle& t : mesh.triangles) std::swap(t[1], t[2]);
    r.inverted_fixed = true;
  }
}

// The warnings of what the steps dropped or fixed.
void warn_repairs(const ValidationReport& r, Warnings& warnings) {
  if (r.degenerate_faces > 0) {
    warnings.push_back({"degenerate_faces", "dropped " + plural(r.degenerate_faces, "degenerate face") +
                                                " (repeated vertex or zero area)"});
  }
  if (r.duplicate_faces > 0) {
    warnings.push_back({"duplicate_faces", "dropped " + plural(r.duplicate_faces, "duplicate face") +
                                               " (the same three vertices as another face)"});
  }
  if (r.inverted_fixed) {
    warnings.push_back({"inverted", "every face was inverted (negative volume); the winding was reversed"});
  }
  if (r.nonmanifold_edges > 0) {
    warnings.push_back({"nonmanifold_edges", plural(r.nonmanifold_edges, "non-manifold edge") +
                                                 " (used by more than two faces)"});
  }
}

}  // namespace

ValidationReport clean_mesh(TriangleMesh& mesh, const CleanOptions& options, Warnings& warnings) {
  ValidationReport r;
  r.input_vertices = mesh.vertices.size();
  r.input_triangles = mesh.triangles.size();
  // Drop triangles whose indices are out of range (a reader bug or a hand-built mesh).
  std::erase_if(mesh.triangles, [&](const Triangle& t) {
    return t[0] >= mesh.vertices.size() || t[1] >= mesh.vertices.size() || t[2] >= mesh.vertices.size();
  });
  merge_vertices(mesh, options, r);
  const std::vector<Triangle> zero_area = drop_degenerate_faces(mesh, r);
  drop_duplicate_faces(mesh, r);
  count_edges(mesh, zero_area, r);
  drop_unreferenced_vertices(mesh);
  count_shells(mesh, r);
  fix_inverted(mesh, r);
  warn_repairs(r, warnings);
  return r;
}

}  // namespace fingerforge
