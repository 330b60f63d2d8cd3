// 3MF in and out through lib3mf 1.8 (the 3MF Consortium's library, Debian lib3mf-dev),
// whose C interface hands out COM-style objects that must each be released.
// Reading: every build item, with its transform, resolving components objects
// recursively (their transforms compose); vertices are converted from the model's unit
// to mm. Writing: one mesh object, one build item, millimetres, deterministic bytes.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <map>
#include <utility>
#include <vector>

#include <Model/COM/NMR_DLLInterfaces.h>

#include "fingerforge/core/io.hpp"
#include "fingerforge/core/rules.hpp"
#include "fingerforge/core/text.hpp"
#include "fingerforge/part/readers.hpp"
#include "part/reader_util.hpp"

namespace fingerforge {

namespace {

using detail::fail;
using detail::num;

// lib3mf's handles are `PLib3MFBase*`; out-parameters are pointers to them.
using Handle = NMR::PLib3MFBase*;

// Owns one lib3mf object and releases it (lib3mf_release) when it goes.
class Com {
 public:
  Com() = default;
  ~Com() { reset(); }
  Com(const Com&) = delete;
  Com& operator=(const Com&) = delete;
  Com(Com&& o) noexcept : h_(std::exchange(o.h_, nullptr)) {}
  Com& operator=(Com&& o) noexcept {
    if (this != &o) {
      reset();
      h_ = std::exchange(o.h_, nullptr);
    }
    return *this;
  }
  [[nodiscard]] Handle get() const { return h_; }
  // For an out-parameter: releases what is held first.
  Handle* out() {
    reset();
    return &h_;
  }
  void reset() {
    if (h_ != nullptr) NMR::lib3mf_release(h_);
    h_ = nullptr;
  }

 private:
  Handle h_ = nullptr;
};

std::string hex(std::uint32_t v) {
  char b[16];
  std::snprintf(b, sizeof b, "0x%08x", v);
  return b;
}

// InputError with lib3mf's own description of the failure of a call on `object`.
void check(LIB3MFRESULT hr, Handle object, const std::string& source, const std::string& doing) {
  if (hr == LIB3MF_OK) return;
  DWORD code = 0;
  LPCSTR message = nullptr;
  if (object != nullptr) NMR::lib3mf_getlasterror(object, &code, &message);
  std::string what = "lib3mf failed ";
  what += doing;
  what += ": ";
  what += (message != nullptr && *message != '\0') ? message : "no error message";
  what += " (lib3mf error " + hex(code != 0 ? code : static_cast<std::uint32_t>(hr)) + ")";
  fail(source, what);
}

// x' = A·x + t; lib3mf's MODELTRANSFORM holds [A | t] row by row.
struct Affine {
  Mat3 A = Mat3::Identity();
  Vec3 t = Vec3::Zero();
  static Affine from(const NMR::MODELTRANSFORM& m) {
    Affine a;
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) a.A(i, j) = m.m_fFields[i][j];
      a.t[i] = m.m_fFields[i][3];
    }
    return a;
  }
  Affine then_inner(const Affine& inner) const { return {A * inner.A, A * inner.t + t}; }  // this ∘ inner
};

double unit_to_mm(DWORD unit, const std::string& source) {
  switch (unit) {
    case NMR::MODELUNIT_MICROMETER: return 0.001;
    case NMR::MODELUNIT_MILLIMETER: return 1.0;
    case NMR::MODELUNIT_CENTIMETER: return 10.0;
    case NMR::MODELUNIT_INCH: return 25.4;
    case NMR::MODELUNIT_FOOT: return 304.8;
    case NMR::MODELUNIT_METER: return 1000.0;
    default: break;
  }
  fail(source, "unknown 3MF unit code " + num(unit));
}

// Nested components can multiply a small file into an enormous mesh; far beyond any
// part a gripper holds, this is refused before anything is allocated.
constexpr std::uint64_t kMaxPlacedTriangles = 100'000'000;
constexpr int kMaxDepth = 32;

struct Counts {
  std::uint64_t vertices = 0;
  std::uint64_t triangles = 0;
};

std::uint64_t sat_add(std::uint64_t a, std::uint64_t b) { return a > UINT64_MAX - b ? UINT64_MAX : a + b; }

class Reader3mf {
 public:
  explicit Reader3mf(const std::string& source) : source_(source) {}

  RawGeometry run(const std::filesystem::path& path) {
    check(NMR::lib3mf_createmodel(model_.out()), nullptr, source_, "to create a model");
    Com reader;
    check(NMR::lib3mf_model_queryreader(model_.get(), "3mf", reader.out()), model_.get(), source_,
          "to create a 3MF reader");
    check(NMR::lib3mf_reader_readfromfileutf8(reader.get(), path.string().c_str()), reader.get(), source_,
          "to read the file");
    collect_reader_warnings(reader.get());
    DWORD unit = NMR::MODELUNIT_MILLIMETER;
    check(NMR::lib3mf_model_getunit(model_.get(), &unit), model_.get(), source_, "to get the unit");
    scale_ = unit_to_mm(unit, source_);

    // Pass 1 counts what the build places (saturating), pass 2 fills the mesh.
    std::vector<std::pair<Com, Affine>> items = build_items();
    Counts total;
    for (const auto& [object, X] : items) {
      const Counts c = count(object.get(), 0);
      total.vertices = sat_add(total.vertices, c.vertices);
      total.triangles = sat_add(total.triangles, c.triangles);
    }
    if (total.triangles > kMaxPlacedTriangles) {
      fail(source_, "the build places " +
                        (total.triangles == UINT64_MAX ? std::string("too many") : num(total.triangles)) +
                        " triangles (through nested components), more than the " + num(kMaxPlacedTriangles) +
                        " fingerforge accepts");
    }
    detail::check_vertex_count(total.vertices, source_);
    g_.mesh.vertices.reserve(total.vertices);
    g_.mesh.triangles.reserve(total.triangles);
    for (const auto& [object, X] : items) place(object.get(), X, 0);

    if (g_.mesh.triangles.empty()) fail(source_, "no triangles: the 3MF build places no mesh with triangles");
    g_.units_in_mm = true;
    g_.bodies = bodies_;
    return std::move(g_);
  }

 private:
  void collect_reader_warnings(Handle reader) {
    DWORD n = 0;
    if (NMR::lib3mf_reader_getwarningcount(reader, &n) != LIB3MF_OK) return;
    for (DWORD i = 0; i < n && i < 8; ++i) {
      DWORD code = 0;
      ULONG needed = 0;
      char buf[512] = {};
      if (NMR::lib3mf_reader_getwarningutf8(reader, i, &code, buf, sizeof buf, &needed) != LIB3MF_OK) continue;
      g_.warnings.push_back({"3mf_reader", source_ + ": lib3mf warning " + hex(code) + ": " + buf});
    }
  }

  std::vector<std::pair<Com, Affine>> build_items() {
    std::vector<std::pair<Com, Affine>> items;
    Com it;
    check(NMR::lib3mf_model_getbuilditems(model_.get(), it.out()), model_.get(), source_, "to list the build items");
    for (;;) {
      BOOL has_next = 0;
      check(NMR::lib3mf_builditemiterator_movenext(it.get(), &has_next), it.get(), source_, "to iterate the build");
      if (!has_next) break;
      Com item;
      check(NMR::lib3mf_builditemiterator_getcurrent(it.get(), item.out()), it.get(), source_, "to get a build item");
      Com object;
      check(NMR::lib3mf_builditem_getobjectresource(item.get(), object.out()), item.get(), source_,
            "to get a build item's object");
      items.emplace_back(std::move(object), transform(item.get(), NMR::lib3mf_builditem_hasobjecttransform,
                                                      NMR::lib3mf_builditem_getobjecttransform,
                                                      "to get a build item's transform"));
    }
    return items;
  }

  // A build item's or a component's transform through lib3mf's pair of calls (has, get);
  // the identity when it has none.
  template <class Has, class Get>
  Affine transform(Handle owner, Has has, Get get, const char* what) {
    BOOL has_transform = 0;
    check(has(owner, &has_transform), owner, source_, what);
    if (!has_transform) return Affine{};
    NMR::MODELTRANSFORM m{};
    check(get(owner, &m), owner, source_, what);
    return Affine::from(m);
  }

  enum class Kind { mesh, components, skipped };

  Kind kind(Handle object) {
    DWORD type = NMR::MODELOBJECTTYPE_MODEL;
    check(NMR::lib3mf_object_gettype(object, &type), object, source_, "to get an object's type");
    if (type == NMR::MODELOBJECTTYPE_SUPPORT || type == NMR::MODELOBJECTTYPE_SOLIDSUPPORT) {
      if (!warned_support_) {
        g_.warnings.push_back(
            {"3mf_support", source_ + ": support objects in the build are not part of the part; skipped"});
        warned_support_ = true;
      }
      return Kind::skipped;
    }
    BOOL yes = 0;
    check(NMR::lib3mf_object_ismeshobject(object, &yes), object, source_, "to get an object's kind");
    if (yes) return Kind::mesh;
    check(NMR::lib3mf_object_iscomponentsobject(object, &yes), object, source_, "to get an object's kind");
    return yes ? Kind::components : Kind::skipped;
  }

  void check_depth(int depth) {
    if (depth > kMaxDepth) {
      fail(source_, "components nested more than " + std::to_string(kMaxDepth) + " levels deep (a cycle?)");
    }
  }

  // A component of a components object, with its own transform.
  std::pair<Com, Affine> component(Handle object, DWORD i) {
    Com c;
    check(NMR::lib3mf_componentsobject_getcomponent(object, i, c.out()), object, source_, "to get a component");
    Com sub;
    check(NMR::lib3mf_component_getobjectresource(c.get(), sub.out()), c.get(), source_, "to get a component's object");
    return {std::move(sub), transform(c.get(), NMR::lib3mf_component_hastransform, NMR::lib3mf_component_gettransform,
                                      "to get a component's transform")};
  }

  DWORD component_count(Handle object) {
    DWORD n = 0;
    check(NMR::lib3mf_componentsobject_getcomponentcount(object, &n), object, source_, "to count components");
    return n;
  }

  Counts count(Handle object, int depth) {
    check_depth(depth);
    DWORD id = 0;
    check(NMR::lib3mf_resource_getresourceid(object, &id), object, source_, "to get an object's id");
    if (const auto found = counts_.find(id); found != counts_.end()) return found->second;
    Counts c;
    switch (kind(object)) {
      case Kind::mesh: {
        DWORD nv = 0;
        DWORD nt = 0;
        check(NMR::lib3mf_meshobject_getvertexcount(object, &nv), object, source_, "to count vertices");
        check(NMR::lib3mf_meshobject_gettrianglecount(object, &nt), object, source_, "to count triangles");
        c = {nv, nt};
        break;
      }
      case Kind::components: {
        const DWORD n = component_count(object);
        for (DWORD i = 0; i < n; ++i) {
          const auto [sub, X] = component(object, i);
          const Counts s = count(sub.get(), depth + 1);
          c.vertices = sat_add(c.vertices, s.vertices);
          c.triangles = sat_add(c.triangles, s.triangles);
        }
        break;
      }
      case Kind::skipped: break;
    }
    counts_[id] = c;
    return c;
  }

  void place(Handle object, const Affine& X, int depth) {
    check_depth(depth);
    switch (kind(object)) {
      case Kind::mesh: place_mesh(object, X); break;
      case Kind::components: {
        const DWORD n = component_count(object);
        for (DWORD i = 0; i < n; ++i) {
          const auto [sub, Xc] = component(object, i);
          place(sub.get(), X.then_inner(Xc), depth + 1);
        }
        break;
      }
      case Kind::skipped: break;
    }
  }

  void place_mesh(Handle mesh, const Affine& X) {
    DWORD nv = 0;
    DWORD nt = 0;
    check(NMR::lib3mf_meshobject_getvertexcount(mesh, &nv), mesh, source_, "to count vertices");
    check(NMR::lib3mf_meshobject_gettrianglecount(mesh, &nt), mesh, source_, "to count triangles");
    if (nt == 0) return;
    std::vector<NMR::MODELMESHVERTEX> v(nv);
    std::vector<NMR::MODELMESHTRIANGLE> t(nt);
    DWORD got = 0;
    if (nv > 0) check(NMR::lib3mf_meshobject_getvertices(mesh, v.data(), nv, &got), mesh, source_, "to get vertices");
    check(NMR::lib3mf_meshobject_gettriangleindices(mesh, t.data(), nt, &got), mesh, source_, "to get triangles");
    const std::uint64_t base = g_.mesh.vertices.size();
    detail::check_vertex_count(base + nv, source_);
    for (DWORD i = 0; i < nv; ++i) {
      const Vec3 p(v[i].m_fPosition[0], v[i].m_fPosition[1], v[i].m_fPosition[2]);
      const Vec3 q = scale_ * (X.A * p + X.t);
      if (!q.allFinite()) fail(source_, "mesh object vertex " + num(i) + ": a coordinate is not finite");
      g_.mesh.vertices.push_back(q);
    }
    for (DWORD i = 0; i < nt; ++i) {
      Triangle tri;
      for (int k = 0; k < 3; ++k) {
        const DWORD idx = t[i].m_nIndices[k];
        if (idx >= nv) {
          fail(source_, "triangle " + num(i) + " refers to vertex " + num(idx) + " of a mesh object with " +
                            plural(nv, "vertex", "vertices"));
        }
        tri[static_cast<std::size_t>(k)] = static_cast<std::uint32_t>(base + idx);
      }
      g_.mesh.triangles.push_back(tri);
    }
    ++bodies_;
  }

  const std::string& source_;
  Com model_;
  double scale_ = 1.0;
  RawGeometry g_;
  std::size_t bodies_ = 0;
  bool warned_support_ = false;
  std::map<DWORD, Counts> counts_;
};

// The UUIDs lib3mf would otherwise draw at random are two FNV-1a hashes of the content
// (core/rules.hpp), so that the written bytes are reproducible.
std::string uuid_from(std::uint64_t hi, std::uint64_t lo) {
  hi = (hi & ~0xF000ull) | 0x5000ull;                  // version 5 (name-based)
  lo = (lo & ~(0xC000ull << 48)) | (0x8000ull << 48);  // RFC 4122 variant
  char b[40];
  std::snprintf(b, sizeof b, "%08x-%04x-%04x-%04x-%012llx", static_cast<unsigned>(hi >> 32),
                static_cast<unsigned>((hi >> 16) & 0xFFFF), static_cast<unsigned>(hi & 0xFFFF),
                static_cast<unsigned>(lo >> 48), static_cast<unsigned long long>(lo & 0xFFFFFFFFFFFFull));
  return b;
}

}  // namespace

RawGeometry read_3mf(const std::filesystem::path& path) {
  const std::string source = path.string();
  try {
    return Reader3mf(source).run(path);
  } catch (const InputError&) {
    throw;
  } catch (const std::bad_alloc&) {
    fail(source, "not enough memory to read the 3MF model");
  } catch (const std::exception& e) {
    fail(source, std::string("lib3mf failed: ") + e.what());
  }
}

void write_3mf(const TriangleMesh& mesh, const std::filesystem::path& path, const std::string& name) {
  const std::string target = path.string();
  if (mesh.vertices.size() > UINT32_MAX || mesh.triangles.size() > UINT32_MAX) {
    fail(target, "the mesh is too large for 3MF (more than 2^32-1 vertices or triangles)");
  }
  std::vector<NMR::MODELMESHVERTEX> v(mesh.vertices.size());
  std::vector<NMR::MODELMESHTRIANGLE> t(mesh.triangles.size());
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    for (int k = 0; k < 3; ++k) v[i].m_fPosition[k] = static_cast<float>(mesh.vertices[i][k]);
  }
  for (std::size_t i = 0; i < mesh.triangles.size(); ++i) {
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t idx = mesh.triangles[i][static_cast<std::size_t>(k)];
      if (idx >= mesh.vertices.size()) {
        fail(target, "cannot write 3MF: triangle " + num(i) + " refers to vertex " + num(idx) + " of " +
                         num(mesh.vertices.size()));
      }
      t[i].m_nIndices[k] = idx;
    }
  }
  Fnv1a64 a;
  Fnv1a64 b{0x84222325cbf29ce4ull};
  for (Fnv1a64* f : {&a, &b}) {
    f->add(name.data(), name.size());
    f->add(v.data(), v.size() * sizeof(NMR::MODELMESHVERTEX));
    f->add(t.data(), t.size() * sizeof(NMR::MODELMESHTRIANGLE));
  }
  const auto uuid = [&](std::uint64_t salt) { return uuid_from(a.h ^ (salt * 0x9E3779B97F4A7C15ull), b.h + salt); };

  Com model;
  check(NMR::lib3mf_createmodel(model.out()), nullptr, target, "to create a model");
  check(NMR::lib3mf_model_setunit(model.get(), NMR::MODELUNIT_MILLIMETER), model.get(), target, "to set the unit");
  Com object;
  check(NMR::lib3mf_model_addmeshobject(model.get(), object.out()), model.get(), target, "to add a mesh object");
  check(NMR::lib3mf_object_setnameutf8(object.get(), name.c_str()), object.get(), target, "to name the object");
  check(NMR::lib3mf_object_setuuidutf8(object.get(), uuid(1).c_str()), object.get(), target, "to set a UUID");
  check(NMR::lib3mf_meshobject_setgeometry(object.get(), v.data(), static_cast<DWORD>(v.size()), t.data(),
                                           static_cast<DWORD>(t.size())),
        object.get(), target, "to set the mesh");
  Com item;
  check(NMR::lib3mf_model_addbuilditem(model.get(), object.get(), nullptr, item.out()), model.get(), target,
        "to add the build item");
  check(NMR::lib3mf_builditem_setuuidutf8(item.get(), uuid(2).c_str()), item.get(), target, "to set a UUID");
  check(NMR::lib3mf_model_setbuilduuidutf8(model.get(), uuid(3).c_str()), model.get(), target, "to set a UUID");
  Com writer;
  check(NMR::lib3mf_model_querywriter(model.get(), "3mf", writer.out()), model.get(), target, "to create a 3MF writer");
  ULONG64 size = 0;
  check(NMR::lib3mf_writer_getstreamsize(writer.get(), &size), writer.get(), target, "to size the 3MF");
  std::vector<BYTE> bytes(size);
  check(NMR::lib3mf_writer_writetobuffer(writer.get(), bytes.data(), size), writer.get(), target, "to write the 3MF");
  write_file(path, std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
}

}  // namespace fingerforge
