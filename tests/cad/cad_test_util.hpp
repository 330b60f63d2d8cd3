#pragma once
// Helpers shared by the cad tests.
#include <cstdint>
#include <map>
#include <utility>

#include "fingerforge/part/mesh.hpp"

namespace fingerforge::test {

// Directed-edge bookkeeping of a mesh: closed and consistently wound means every edge
// is used exactly once in each direction.
struct EdgeCheck {
  std::size_t edges = 0;     // undirected
  std::size_t bad = 0;       // undirected edges not used exactly once each way
  [[nodiscard]] bool closed() const { return bad == 0 && edges > 0; }
};

inline EdgeCheck check_edges(const TriangleMesh& m) {
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> use;  // (min, max) → +1 per a→b with a<b, +100 per b→a
  for (const Triangle& t : m.triangles) {
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t a = t[k], b = t[(k + 1) % 3];
      if (a < b) {
        use[{a, b}] += 1;
      } else {
        use[{b, a}] += 100;
      }
    }
  }
  EdgeCheck c;
  c.edges = use.size();
  for (const auto& [e, n] : use) {
    if (n != 101) ++c.bad;
  }
  return c;
}

}  // namespace fingerforge::test
