#pragma once
// Fixtures shared by the test suites: exact meshes, temporary folders, the corpus in
// ../shared, and running the fingerforge executable.
#include <array>
#include <filesystem>
#include <initializer_list>
#include <optional>
#include <string>

#include "fingerforge/part/mesh.hpp"

namespace fingerforge::test {

// Axis-aligned box [0,a]×[0,b]×[0,c] shifted by `origin`, 12 outward triangles.
TriangleMesh box_mesh(double a, double b, double c, const Vec3& origin = Vec3::Zero());
// Regular n-gon prism of circumradius r, height h, axis along z from z0 to z0+h.
TriangleMesh prism_mesh(int n, double r, double h, double z0 = 0.0);
// A polygon (counter-clockwise, star-shaped about its centroid, or about `centre` when
// given) extruded from z0 to z1; the caps are fanned from that point.
TriangleMesh extrude_polygon(const std::vector<Vec2>& polygon, double z0, double z1,
                             std::optional<Vec2> centre = std::nullopt);
// The two meshes as one (b's vertices after a's).
TriangleMesh merged(TriangleMesh a, const TriangleMesh& b);
// Points of an ellipse with semi-axes a (x) and b (y), counter-clockwise.
std::vector<Vec2> ellipse_polygon(double a, double b, int n);
// A w (x) × h (y) rectangle centred on the origin, counter-clockwise.
std::vector<Vec2> rectangle_polygon(double w, double h);

// The side walls of a w × h × t box centred on the origin, sampled every `step` mm, with
// outward normals; the top and bottom are left out (no tip line can reach them).
PointCloud box_walls(double w, double h, double t, double step);

// Tetrahedron with the given corners (oriented outward whatever their order).
TriangleMesh tetra_mesh(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d);
// Every triangle reversed.
TriangleMesh inverted(TriangleMesh mesh);

// A fresh empty folder below the system temp folder, removed by the destructor.
class TempDir {
 public:
  explicit TempDir(const std::string& tag = "ff");
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  [[nodiscard]] const std::filesystem::path& path() const { return path_; }
  [[nodiscard]] std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

 private:
  std::filesystem::path path_;
};

void write_text(const std::filesystem::path& path, const std::string& text);
std::string read_text(const std::filesystem::path& path);

// What a design run's results are for byte-identity checks: result.json without its
// provenance block, and the five CSV tables, in one string.
std::string run_results(const std::filesystem::path& out_dir);

// ../shared/data/objects when present (FINGERFORGE_SHARED_DIR, else the folder configured
// at build time), else nullopt.
std::optional<std::filesystem::path> corpus_dir();

// A file of the corpus by its path below data/objects: `path` when it is there, else
// `missing` says why it is not (no corpus, or not this file).
struct CorpusFile {
  std::filesystem::path path;
  std::string missing;
};
CorpusFile corpus_file(const std::string& relative);

// The `parts:` list of a job over corpus files: one line "  - {name: N, file: '<corpus>/F', K}"
// for each {N, F, K} (K: the part's other keys, e.g. "units: m, mass: 400").
std::string corpus_parts_yaml(const std::filesystem::path& corpus,
                              std::initializer_list<std::array<const char*, 3>> parts);

// A test parameter's name for GoogleTest: every character that is not a letter or a digit
// becomes '_'.
std::string test_name(std::string text);

}  // namespace fingerforge::test

// Declares `const std::filesystem::path var`, the corpus file `relative`, or skips the test
// saying why it is absent.
#define FF_CORPUS_FILE_OR_SKIP(var, relative)                                  \
  const ::fingerforge::test::CorpusFile var##_found = ::fingerforge::test::corpus_file(relative); \
  if (!var##_found.missing.empty()) GTEST_SKIP() << var##_found.missing;       \
  const std::filesystem::path var = var##_found.path

namespace fingerforge::test {

struct CommandResult {
  int exit_code = -1;     // -1 when killed by a signal
  int signal = 0;
  std::string out;        // stdout
  std::string err;        // stderr
};
// Runs the fingerforge executable (FINGERFORGE_EXE, else the one built here) with the given argument string
// (passed through /bin/sh), capturing stdout and stderr.
CommandResult run_fingerforge(const std::string& args);
// The same, run from the working folder `dir`.
CommandResult run_fingerforge_in(const std::filesystem::path& dir, const std::string& args);
// A shell command (through /bin/sh), capturing stdout and stderr.
CommandResult run_command(const std::string& command);
// The fingerforge executable run by the two above.
std::string fingerforge_exe();

}  // namespace fingerforge::test
