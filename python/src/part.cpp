// fingerforge.load_part and fingerforge.Part (docs/python.md "Parts"): the library's part
// pipeline (part/part.hpp), with the geometry as read-only NumPy views of the Part's own storage.
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <optional>
#include <string>

#include "bindings.hpp"
#include "fingerforge/core/error.hpp"
#include "fingerforge/part/part.hpp"

namespace fingerforge::py_bindings {

namespace {

static_assert(sizeof(Vec3) == 3 * sizeof(double), "a vector of Vec3 must be an (n, 3) array of doubles");
static_assert(sizeof(Triangle) == 3 * sizeof(std::uint32_t), "a vector of Triangle must be an (n, 3) array");

// A loaded part and the mass the caller gave (the library's Part has volume, not mass).
struct PyPart {
  Part part;
  std::optional<double> mass_g;
};

py::array_t<double> rows(const std::vector<Vec3>& v, py::handle self) {
  return readonly_view(v.empty() ? nullptr : v.front().data(), v.size(), 3, self);
}

Vec3 vec3_arg(const std::vector<double>& v, const char* field) {
  if (v.size() != 3) {
    throw InputError(std::string(field) + ": expected three numbers, found " + std::to_string(v.size()));
  }
  return {v[0], v[1], v[2]};
}

}  // namespace

void init_part(py::module_& m) {
  py::class_<PyPart, std::shared_ptr<PyPart>>(m, "Part", R"(A part loaded, validated and moved to its object frame O.

O has its origin at the centre of mass and +z towards the gripper (SPEC §1); lengths are mm.
`vertices`, `faces`, `points` and `normals` are read-only NumPy views of the part's own
storage (no copy): they keep the Part alive.)")
      .def_property_readonly(
          "vertices", [](py::object self) { return rows(self.cast<PyPart&>().part.mesh_O.vertices, self); },
          "(n, 3) float64, mm, frame O: the mesh's vertices (empty for a point cloud). A read-only view.")
      .def_property_readonly(
          "faces",
          [](py::object self) {
            const auto& t = self.cast<PyPart&>().part.mesh_O.triangles;
            return readonly_view(t.empty() ? nullptr : t.front().data(), t.size(), 3, self);
          },
          "(m, 3) uint32: the triangles' vertex indices, outward by the right-hand rule. A read-only view.")
      .def_property_readonly(
          "points", [](py::object self) { return rows(self.cast<PyPart&>().part.cloud_O.points, self); },
          "(n, 3) float64, mm, frame O: a point cloud's points (empty for a mesh). A read-only view.")
      .def_property_readonly(
          "normals", [](py::object self) { return rows(self.cast<PyPart&>().part.cloud_O.normals, self); },
          "(n, 3) float64: a point cloud's outward unit normals (empty for a mesh). A read-only view.")
      .def_property_readonly("source", [](const PyPart& p) { return p.part.source; }, "The file it was read from.")
      .def_property_readonly("format", [](const PyPart& p) { return std::string(format_name(p.part.format)); },
                             "The file's format: 'STL', 'OBJ', 'PLY', 'OFF', '3MF', 'STEP', 'IGES'.")
      .def_property_readonly("is_point_cloud", [](const PyPart& p) { return p.part.is_point_cloud; },
                             "True for an oriented point cloud (points and normals), False for a mesh.")
      .def_property_readonly("units", [](const PyPart& p) { return std::string(unit_name(p.part.units)); },
                             "The units applied to the file ('mm' for a file that declares its own).")
      .def_property_readonly("scale", [](const PyPart& p) { return p.part.scale; },
                             "The caller's factor after the units.")
      .def_property_readonly("volume", [](const PyPart& p) { return p.part.mass.volume; }, "Volume, mm³.")
      .def_property_readonly("mass", [](const PyPart& p) { return p.mass_g; },
                             "The mass given to load_part (g), or None.")
      .def_property_readonly(
          "com", [](const PyPart& p) { return Vec3(p.part.com_file_mm); },
          "(3,) float64: the centre of mass in the file's axes, mm (after units and scale, before up and rotation); "
          "the origin of O.")
      .def_property_readonly("com_given", [](const PyPart& p) { return p.part.com_given; },
                             "True when the COM was given, not computed from a uniform density.")
      .def_property_readonly(
          "inertia",
          [](const PyPart& p) -> std::optional<Mat3> {
            if (!p.mass_g || p.part.mass.volume == 0.0) return std::nullopt;
            return Mat3(p.part.mass.inertia_per_density * (*p.mass_g / p.part.mass.volume));
          },
          "(3, 3) float64: the inertia tensor about the COM in O's axes, g·mm², for a uniform density of the "
          "given mass; None without a mass.")
      .def_property_readonly(
          "inertia_per_density", [](const PyPart& p) { return Mat3(p.part.mass.inertia_per_density); },
          "(3, 3) float64: the inertia tensor about the COM in O's axes per unit density, mm⁵.")
      .def_property_readonly("R_OF", [](const PyPart& p) { return Mat3(p.part.R_OF); },
                             "(3, 3) float64: the rotation from the file's axes to O's.")
      .def_property_readonly("bbox_min", [](const PyPart& p) { return Vec3(p.part.bbox_O.min); }, "mm, frame O.")
      .def_property_readonly("bbox_max", [](const PyPart& p) { return Vec3(p.part.bbox_O.max); }, "mm, frame O.")
      .def_property_readonly("extents", [](const PyPart& p) { return Vec3(p.part.bbox_O.extents()); },
                             "(3,) float64: the bounding box's extents in O, mm.")
      .def_property_readonly("z_top", [](const PyPart& p) { return p.part.z_top; }, "The largest z in O, mm.")
      .def_property_readonly("bodies", [](const PyPart& p) { return p.part.bodies; },
                             "Solids or objects in the file (an assembly becomes one part).")
      .def_property_readonly(
          "warnings",
          [](const PyPart& p) {
            py::list out;
            for (const Warning& w : p.part.warnings) out.append(py::make_tuple(w.code, w.message));
            return out;
          },
          "The load's warnings as (code, message) pairs.")
      .def("__repr__", [](const PyPart& p) {
        const Vec3 e = p.part.bbox_O.extents();
        return "<fingerforge.Part " + p.part.source.filename().string() + ": " +
               std::to_string(p.part.is_point_cloud ? p.part.cloud_O.points.size() : p.part.mesh_O.triangles.size()) +
               (p.part.is_point_cloud ? " points, " : " triangles, ") + std::to_string(e.x()) + " x " +
               std::to_string(e.y()) + " x " + std::to_string(e.z()) + " mm>";
      });

  m.def(
      "load_part",
      [](const std::filesystem::path& path, std::optional<std::string> units, double scale, const std::string& up,
         std::optional<std::vector<double>> rotate_deg, std::optional<std::vector<double>> com,
         std::optional<double> mass, std::optional<double> chordal_deflection,
         std::optional<double> angular_deflection) {
        LoadOptions o;
        if (units) {
          o.units = parse_unit(*units);
          o.units_given = true;
        }
        o.scale = scale;
        o.up = parse_up_axis(up);
        if (rotate_deg) o.rotate_deg = vec3_arg(*rotate_deg, "rotate_deg");
        if (com) o.com_file = vec3_arg(*com, "com");
        if (chordal_deflection) o.read.chordal_deflection_mm = *chordal_deflection;
        if (angular_deflection) o.read.angular_deflection_rad = *angular_deflection;
        validate_tessellation(o.read);
        if (mass && !(*mass > 0.0)) throw InputError("mass: expected a mass in g > 0, found " + std::to_string(*mass));
        auto p = std::make_shared<PyPart>();
        {
          py::gil_scoped_release release;  // STEP import and repair can take seconds
          p->part = load_part(path, o);
        }
        p->mass_g = mass;
        return p;
      },
      py::arg("path"), py::kw_only(), py::arg("units") = py::none(), py::arg("scale") = 1.0, py::arg("up") = "+z",
      py::arg("rotate_deg") = py::none(), py::arg("com") = py::none(), py::arg("mass") = py::none(),
      py::arg("chordal_deflection") = py::none(), py::arg("angular_deflection") = py::none());
}

}  // namespace fingerforge::py_bindings
