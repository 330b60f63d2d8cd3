// Convex pieces of the part over the fingers' band (docs/validation.md "Collision geometry").
#include "fingerforge/sim/decomposition.hpp"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Partition_traits_2.h>
#include <CGAL/Polygon_2.h>
#include <CGAL/partition_2.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <iterator>
#include <limits>
#include <list>
#include <map>
#include <utility>

#include "fingerforge/contact/section.hpp"
#include "fingerforge/core/error.hpp"

namespace fingerforge::sim {

namespace {

using Key = std::pair<std::uint64_t, std::uint64_t>;
Key key_of(const Vec2& p) { return {std::bit_cast<std::uint64_t>(p.x()), std::bit_cast<std::uint64_t>(p.y())}; }

double cross(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

// Drops repeated vertices and vertices within kCollinearMm of the chord of their
// neighbours (the extra crossings a tessellated flat wall leaves in a section).
constexpr double kDuplicateMm = 1e-9;
constexpr double kCollinearMm = 1e-7;

Polygon2 clean_polygon(Polygon2 p) {
  bool changed = true;
  while (changed && p.size() >= 3) {
    changed = false;
    Polygon2 out;
    out.reserve(p.size());
    const std::size_t n = p.size();
    for (std::size_t i = 0; i < n; ++i) {
      const Vec2& prev = out.empty() ? p[(i + n - 1) % n] : out.back();
      const Vec2& cur = p[i];
      const Vec2& next = p[(i + 1) % n];
      if ((cur - prev).norm() <= kDuplicateMm) {
        changed = true;
        continue;
      }
      const Vec2 chord = next - prev;
      const double len = chord.norm();
      if (len > kDuplicateMm) {
        const double dist = std::abs(cross(chord, cur - prev)) / len;
        const double along = chord.dot(cur - prev);
        if (dist <= kCollinearMm && along > 0 && along < len * len) {
          changed = true;
          continue;
        }
      }
      out.push_back(cur);
    }
    p = std::move(out);
  }
  return p;
}

// Fills reflex vertices shallower than `tolerance` (their distance from the chord of their
// neighbours), repeatedly: a tessellated wall cut between its vertex rows zigzags by up to
// the chordal deflection, and each of those dents would cost the partition a piece. The
// polygon only grows, by at most `tolerance`.
Polygon2 fill_shallow_dents(Polygon2 p, double tolerance) {
  if (tolerance <= 0) return p;
  bool changed = true;
  while (changed && p.size() > 3) {
    changed = false;
    Polygon2 out;
    out.reserve(p.size());
    const std::size_t n = p.size();
    std::size_t i = 0;
    for (; i < n; ++i) {
      const Vec2& prev = out.empty() ? p[n - 1] : out.back();
      const Vec2& cur = p[i];
      const Vec2& next = p[(i + 1) % n];
      const Vec2 chord = next - prev;
      const double len = chord.norm();
      const double turn = cross(cur - prev, next - cur);  // < 0: reflex (counter-clockwise polygon)
      if (turn < 0 && len > 0 && cross(chord, cur - prev) / len < tolerance && (out.size() + (n - i - 1)) >= 3) {
        changed = true;
        continue;
      }
      out.push_back(cur);
    }
    p = std::move(out);
  }
  return p;
}

// Andrew's monotone chain, counter-clockwise, no collinear points.
Polygon2 convex_hull(std::vector<Vec2> pts) {
  std::sort(pts.begin(), pts.end(), [](const Vec2& a, const Vec2& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  pts.erase(std::unique(pts.begin(), pts.end()), pts.end());
  if (pts.size() < 3) return pts;
  Polygon2 h(2 * pts.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    while (k >= 2 && cross(h[k - 1] - h[k - 2], pts[i] - h[k - 2]) <= 0) --k;
    h[k++] = pts[i];
  }
  for (std::size_t i = pts.size() - 1, t = k + 1; i > 0; --i) {
    while (k >= t && cross(h[k - 1] - h[k - 2], pts[i - 1] - h[k - 2]) <= 0) --k;
    h[k++] = pts[i - 1];
  }
  h.resize(k - 1);
  return h;
}

bool same_pieces(const std::vector<Polygon2>& a, const std::vector<Polygon2>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i].size() != b[i].size()) return false;
    for (std::size_t j = 0; j < a[i].size(); ++j) {
      if ((a[i][j] - b[i][j]).cwiseAbs().maxCoeff() > 1e-6) return false;
    }
  }
  return true;
}

// MuJoCo's mesh compiler (Qhull, then the mesh volume) refuses pieces that are nearly flat.
constexpr double kMinPieceAreaMm2 = 1e-3;

struct SlabPieces {
  std::vector<Polygon2> pieces;
  std::size_t fallbacks = 0, open_chains = 0, slivers = 0;
};

SlabPieces slab_pieces(const TriangleMesh& mesh, double z, double dent_tolerance) {
  SlabPieces out;
  const Section section = cross_section(mesh, z);
  const SectionLoops loops = section_loops(section);
  out.open_chains = loops.open_chains;
  std::vector<Polygon2> pieces;
  if (loops.open_chains > 0) {
    // A defect of the mesh: keep the part solid with the hull of what was cut.
    std::vector<Vec2> pts;
    for (const SectionSegment& s : section.segments) {
      pts.push_back(s.a);
      pts.push_back(s.b);
    }
    pieces.push_back(convex_hull(std::move(pts)));
    ++out.fallbacks;
  } else {
    for (const Polygon2& loop : loops.outer) {
      bool fell_back = false;
      for (Polygon2& piece : convex_partition(loop, dent_tolerance, &fell_back)) pieces.push_back(std::move(piece));
      if (fell_back) ++out.fallbacks;
    }
  }
  for (Polygon2& p : pieces) {
    if (p.size() >= 3 && signed_area(p) >= kMinPieceAreaMm2) {
      out.pieces.push_back(std::move(p));
    } else {
      ++out.slivers;
    }
  }
  return out;
}

}  // namespace

double signed_area(const Polygon2& p) {
  double a = 0.0;
  for (std::size_t i = 0, n = p.size(); i < n; ++i) a += cross(p[i], p[(i + 1) % n]);
  return 0.5 * a;
}

SectionLoops section_loops(const Section& section) {
  struct Oriented {
    Vec2 a, b;
  };
  std::vector<Oriented> segs;
  segs.reserve(section.segments.size());
  for (const SectionSegment& s : section.segments) {
    if (s.a == s.b) continue;
    // Outward normal on the right of the direction of travel: the part on the left.
    const Vec2 d = s.b - s.a;
    const Vec2 right(d.y(), -d.x());
    if (right.x() * s.n_out_O.x() + right.y() * s.n_out_O.y() >= 0) {
      segs.push_back({s.a, s.b});
    } else {
      segs.push_back({s.b, s.a});
    }
  }
  std::multimap<Key, std::size_t> by_start;
  for (std::size_t i = 0; i < segs.size(); ++i) by_start.emplace(key_of(segs[i].a), i);
  std::vector<bool> used(segs.size(), false);
  SectionLoops loops;
  for (std::size_t first = 0; first < segs.size(); ++first) {
    if (used[first]) continue;
    Polygon2 loop;
    const Key start = key_of(segs[first].a);
    std::size_t cur = first;
    bool closed = false;
    while (true) {
      used[cur] = true;
      loop.push_back(segs[cur].a);
      const Key end = key_of(segs[cur].b);
      if (end == start) {
        closed = true;
        break;
      }
      std::size_t next = segs.size();
      auto [lo, hi] = by_start.equal_range(end);
      for (auto it = lo; it != hi; ++it) {
        if (!used[it->second] && it->second < next) next = it->second;  // lowest index: deterministic
      }
      if (next == segs.size()) break;
      cur = next;
    }
    if (!closed || loop.size() < 3) {
      ++loops.open_chains;
      continue;
    }
    (signed_area(loop) > 0 ? loops.outer : loops.holes).push_back(std::move(loop));
  }
  return loops;
}

std::vector<Polygon2> convex_partition(const Polygon2& ccw_polygon, double dent_tolerance, bool* fell_back) {
  using K = CGAL::Exact_predicates_inexact_constructions_kernel;
  using Traits = CGAL::Partition_traits_2<K>;
  if (fell_back) *fell_back = false;
  Polygon2 p = clean_polygon(ccw_polygon);
  if (dent_tolerance > 0) {
    Polygon2 filled = fill_shallow_dents(p, dent_tolerance);
    CGAL::Polygon_2<K> test;
    for (const Vec2& v : filled) test.push_back(K::Point_2(v.x(), v.y()));
    if (filled.size() >= 3 && test.is_simple()) p = std::move(filled);  // else keep every dent
  }
  if (p.size() < 3) return {};
  CGAL::Polygon_2<K> poly;
  for (const Vec2& v : p) poly.push_back(K::Point_2(v.x(), v.y()));
  if (!poly.is_simple() || poly.orientation() != CGAL::COUNTERCLOCKWISE) {
    if (fell_back) *fell_back = true;
    return {convex_hull(p)};
  }
  if (poly.is_convex()) return {p};
  std::list<Traits::Polygon_2> parts;
  CGAL::approx_convex_partition_2(poly.vertices_begin(), poly.vertices_end(), std::back_inserter(parts));
  std::vector<Polygon2> out;
  out.reserve(parts.size());
  for (const Traits::Polygon_2& part : parts) {
    Polygon2 q;
    for (auto v = part.vertices_begin(); v != part.vertices_end(); ++v) q.emplace_back(v->x(), v->y());
    q = clean_polygon(std::move(q));
    if (q.size() >= 3) out.push_back(std::move(q));
  }
  return out;
}

std::vector<Vec3> support_points(const std::vector<Vec3>& points, int directions) {
  std::vector<Vec3> dirs{Vec3::UnitX(), -Vec3::UnitX(), Vec3::UnitY(), -Vec3::UnitY(), Vec3::UnitZ(), -Vec3::UnitZ()};
  const double golden = M_PI * (3.0 - std::sqrt(5.0));
  for (int i = 0; i < directions; ++i) {
    const double z = 1.0 - 2.0 * (i + 0.5) / directions;
    const double r = std::sqrt(std::max(0.0, 1.0 - z * z));
    dirs.emplace_back(r * std::cos(golden * i), r * std::sin(golden * i), z);
  }
  std::vector<std::size_t> chosen;
  for (const Vec3& d : dirs) {
    std::size_t best = 0;
    double best_v = -std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < points.size(); ++i) {
      const double v = points[i].dot(d);
      if (v > best_v) {
        best_v = v;
        best = i;
      }
    }
    if (!points.empty() && std::find(chosen.begin(), chosen.end(), best) == chosen.end()) chosen.push_back(best);
  }
  std::vector<Vec3> out;
  out.reserve(chosen.size());
  for (std::size_t i : chosen) out.push_back(points[i]);
  return out;
}

void DecompositionSettings::validate(const std::string& field) const {
  auto fail = [&](const std::string& key, const std::string& what) {
    throw InputError(field + "." + key + ": " + what);
  };
  if (!(min_slab > 0) || !std::isfinite(min_slab)) fail("min_slab", "expected a thickness > 0 (mm)");
  if (!(max_slab >= min_slab) || !std::isfinite(max_slab)) fail("max_slab", "expected a thickness ≥ min_slab (mm)");
  if (max_slabs < 1) fail("max_slabs", "expected at least 1");
  if (!(dent_tolerance >= 0) || !std::isfinite(dent_tolerance)) fail("dent_tolerance", "expected a length ≥ 0 (mm)");
}

Decomposition decompose_band(const TriangleMesh& mesh_O, double z_lo, double z_hi, const DecompositionSettings& s,
                             const std::optional<ContactSlab>& contact) {
  s.validate("sim.collision");
  if (!(z_hi > z_lo)) {
    throw InputError("sim collision band: expected z_hi > z_lo, found [" + std::to_string(z_lo) + ", " +
                     std::to_string(z_hi) + "] mm");
  }
  if (contact && !(contact->z0 >= z_lo && contact->z1 <= z_hi && contact->z0 < contact->z1 &&
                   contact->z_section >= contact->z0 && contact->z_section <= contact->z1)) {
    throw InputError("sim collision band: the tips' slab [" + std::to_string(contact->z0) + ", " +
                     std::to_string(contact->z1) + "] mm (section at " + std::to_string(contact->z_section) +
                     ") is not inside the band [" + std::to_string(z_lo) + ", " + std::to_string(z_hi) + "] mm");
  }
  std::vector<double> levels;
  levels.reserve(mesh_O.vertices.size());
  for (const Vec3& v : mesh_O.vertices) levels.push_back(v.z());
  std::sort(levels.begin(), levels.end());
  levels.erase(std::unique(levels.begin(), levels.end()), levels.end());

  // The contact slab's bounds are fixed; vertex levels give way to them.
  std::vector<double> fixed;
  if (contact) {
    if (contact->z0 > z_lo) fixed.push_back(contact->z0);
    if (contact->z1 < z_hi) fixed.push_back(contact->z1);
  }
  const auto near_contact = [&](double z) {
    return contact && z > contact->z0 - s.min_slab && z < contact->z1 + s.min_slab;
  };
  std::vector<double> bounds{z_lo};
  std::size_t next_fixed = 0;
  for (double z : levels) {
    while (next_fixed < fixed.size() && fixed[next_fixed] <= z) bounds.push_back(fixed[next_fixed++]);
    if (near_contact(z)) continue;
    if (z > bounds.back() + s.min_slab && z < z_hi - s.min_slab) bounds.push_back(z);
  }
  while (next_fixed < fixed.size()) bounds.push_back(fixed[next_fixed++]);
  bounds.push_back(z_hi);
  const auto is_contact_slab = [&](double a, double b) {
    return contact && a >= contact->z0 && b <= contact->z1;
  };
  std::vector<double> fine{bounds.front()};
  for (std::size_t i = 0; i + 1 < bounds.size(); ++i) {
    const double t = bounds[i + 1] - bounds[i];
    const int n = is_contact_slab(bounds[i], bounds[i + 1])
                      ? 1
                      : std::max(1, static_cast<int>(std::ceil(t / s.max_slab - 1e-9)));
    for (int k = 1; k < n; ++k) fine.push_back(bounds[i] + t * k / n);
    fine.push_back(bounds[i + 1]);
  }

  Decomposition d;
  d.z_lo = z_lo;
  d.z_hi = z_hi;
  std::vector<std::vector<Polygon2>> slabs;
  std::vector<double> merged{fine.front()};
  for (std::size_t i = 0; i + 1 < fine.size(); ++i) {
    double z = is_contact_slab(fine[i], fine[i + 1]) ? contact->z_section : 0.5 * (fine[i] + fine[i + 1]);
    // Never cut exactly at a vertex level: faces lying in the plane are not in a section.
    const auto it = std::lower_bound(levels.begin(), levels.end(), z - 1e-9);
    if (it != levels.end() && std::abs(*it - z) <= 1e-9) z += 1e-6;
    SlabPieces sp = slab_pieces(mesh_O, z, s.dent_tolerance);
    d.fallback_hulls += sp.fallbacks;
    d.open_chains += sp.open_chains;
    d.dropped_slivers += sp.slivers;
    if (!slabs.empty() && same_pieces(slabs.back(), sp.pieces)) {
      merged.back() = fine[i + 1];
    } else {
      slabs.push_back(std::move(sp.pieces));
      merged.push_back(fine[i + 1]);
    }
  }
  if (static_cast<int>(slabs.size()) > s.max_slabs) {
    throw InputError("sim.collision.max_slabs: the band [" + std::to_string(z_lo) + ", " + std::to_string(z_hi) +
                     "] mm needs " + std::to_string(slabs.size()) + " slabs, more than " +
                     std::to_string(s.max_slabs) + "; raise it or sim.collision.min_slab");
  }
  d.slab_bounds = merged;
  for (std::size_t i = 0; i < slabs.size(); ++i) {
    for (Polygon2& p : slabs[i]) d.prisms.push_back({std::move(p), merged[i], merged[i + 1]});
  }
  return d;
}

}  // namespace fingerforge::sim
