#include "support/support.hpp"

#include <cctype>
#include <sys/wait.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>
#include <stdexcept>

namespace fingerforge::test {

namespace fs = std::filesystem;

TriangleMesh box_mesh(double a, double b, double c, const Vec3& origin) {
  TriangleMesh m;
  for (int i = 0; i < 8; ++i) {
    m.vertices.push_back(origin + Vec3((i & 1) ? a : 0.0, (i & 2) ? b : 0.0, (i & 4) ? c : 0.0));
  }
  // Outward, counter-clockwise seen from outside.
  m.triangles = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                 {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  return m;
}

PointCloud box_walls(double w, double h, double t, double step) {
  PointCloud c;
  for (double z = -t / 2; z <= t / 2 + 1e-9; z += step) {
    for (double x = -w / 2; x <= w / 2 + 1e-9; x += step) {
      c.points.emplace_back(x, -h / 2, z), c.normals.emplace_back(0, -1, 0);
      c.points.emplace_back(x, h / 2, z), c.normals.emplace_back(0, 1, 0);
    }
    for (double y = -h / 2 + step; y <= h / 2 - step + 1e-9; y += step) {
      c.points.emplace_back(-w / 2, y, z), c.normals.emplace_back(-1, 0, 0);
      c.points.emplace_back(w / 2, y, z), c.normals.emplace_back(1, 0, 0);
    }
  }
  return c;
}

TriangleMesh merged(TriangleMesh a, const TriangleMesh& b) {
  const auto off = static_cast<std::uint32_t>(a.vertices.size());
  for (const Vec3& v : b.vertices) a.vertices.push_back(v);
  for (Triangle t : b.triangles) a.triangles.push_back({t[0] + off, t[1] + off, t[2] + off});
  return a;
}

TriangleMesh prism_mesh(int n, double r, double h, double z0) {
  std::vector<Vec2> ngon;
  for (int i = 0; i < n; ++i) {
    const double t = 2.0 * M_PI * i / n;
    ngon.emplace_back(r * std::cos(t), r * std::sin(t));
  }
  return extrude_polygon(ngon, z0, z0 + h, Vec2::Zero());
}

TriangleMesh extrude_polygon(const std::vector<Vec2>& poly, double z0, double z1, std::optional<Vec2> centre) {
  TriangleMesh m;
  Vec2 c = Vec2::Zero();
  for (const Vec2& p : poly) c += p;
  c /= static_cast<double>(poly.size());
  if (centre) c = *centre;
  const auto n = static_cast<std::uint32_t>(poly.size());
  for (double z : {z0, z1}) {
    for (const Vec2& p : poly) m.vertices.emplace_back(p.x(), p.y(), z);
  }
  m.vertices.emplace_back(c.x(), c.y(), z0);
  m.vertices.emplace_back(c.x(), c.y(), z1);
  const std::uint32_t cb = 2 * n, ct = 2 * n + 1;
  for (std::uint32_t i = 0; i < n; ++i) {
    const std::uint32_t j = (i + 1) % n;
    m.triangles.push_back({cb, j, i});
    m.triangles.push_back({ct, n + i, n + j});
    m.triangles.push_back({i, j, n + j});
    m.triangles.push_back({i, n + j, n + i});
  }
  return m;
}

std::vector<Vec2> ellipse_polygon(double a, double b, int n) {
  std::vector<Vec2> p;
  for (int i = 0; i < n; ++i) {
    const double t = 2 * M_PI * i / n;
    p.emplace_back(a * std::cos(t), b * std::sin(t));
  }
  return p;
}

std::vector<Vec2> rectangle_polygon(double w, double h) {
  return {{-w / 2, -h / 2}, {w / 2, -h / 2}, {w / 2, h / 2}, {-w / 2, h / 2}};
}

TriangleMesh tetra_mesh(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  TriangleMesh m;
  m.vertices = {a, b, c, d};
  m.triangles = {{0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {0, 3, 2}};
  if ((b - a).cross(c - a).dot(d - a) < 0) {
    for (auto& t : m.triangles) std::swap(t[1], t[2]);
  }
  return m;
}

TriangleMesh inverted(TriangleMesh mesh) {
  for (auto& t : mesh.triangles) std::swap(t[1], t[2]);
  return mesh;
}

TempDir::TempDir(const std::string& tag) {
  std::random_device rd;
  for (int attempt = 0; attempt < 100; ++attempt) {
    auto p = fs::temp_directory_path() / (tag + "-" + std::to_string(rd()) + std::to_string(attempt));
    if (fs::create_directories(p)) {
      path_ = p;
      return;
    }
  }
  throw std::runtime_error("cannot create a temporary folder");
}

TempDir::~TempDir() {
  std::error_code ec;
  fs::remove_all(path_, ec);
}

void write_text(const fs::path& path, const std::string& text) {
  std::ofstream f(path, std::ios::binary);
  f << text;
  if (!f) throw std::runtime_error("cannot write " + path.string());
}

std::string read_text(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::ostringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

std::string run_results(const fs::path& out) {
  nlohmann::json j = nlohmann::json::parse(read_text(out / "result.json"));
  j.erase("provenance");
  std::string s = j.dump();
  for (const char* csv : {"feasible_counts.csv", "best_worst.csv", "fingertip_scores.csv", "chosen_grasps.csv",
                          "epsilon_comparison.csv"}) {
    s += "\n--" + std::string(csv) + "\n" + read_text(out / csv);
  }
  return s;
}

std::optional<fs::path> corpus_dir() {
  const char* shared = std::getenv("FINGERFORGE_SHARED_DIR");
  if (shared == nullptr || *shared == '\0') shared = FINGERFORGE_SHARED_DIR_DEFAULT;
  if (*shared == '\0') return std::nullopt;
  fs::path p = fs::path(shared) / "data" / "objects";
  if (!fs::is_directory(p)) return std::nullopt;
  return p;
}

CorpusFile corpus_file(const std::string& relative) {
  const auto dir = corpus_dir();
  if (!dir) return {{}, "../shared/data/objects is not present: corpus test skipped"};
  const fs::path file = *dir / relative;
  if (!fs::exists(file)) return {file, file.string() + " is not in this corpus"};
  return {file, ""};
}

std::string corpus_parts_yaml(const fs::path& corpus, std::initializer_list<std::array<const char*, 3>> parts) {
  std::string yaml = "parts:\n";
  for (const auto& [name, file, keys] : parts) {
    yaml += std::string("  - {name: ") + name + ", file: '" + (corpus / file).string() + "', " + keys + "}\n";
  }
  return yaml;
}

std::string test_name(std::string text) {
  for (char& c : text) {
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  }
  return text;
}

std::string fingerforge_exe() {
  const char* exe = std::getenv("FINGERFORGE_EXE");
  if (exe == nullptr || *exe == '\0') exe = FINGERFORGE_EXE_DEFAULT;
  return exe;
}

CommandResult run_command(const std::string& command) {
  TempDir tmp("ff-run");
  const std::string cmd = "( " + command + " ) > '" + (tmp / "out").string() + "' 2> '" + (tmp / "err").string() +
                          "' < /dev/null";
  const int status = std::system(cmd.c_str());
  CommandResult r;
  if (WIFEXITED(status)) {
    r.exit_code = WEXITSTATUS(status);
    if (r.exit_code > 128) {  // the shell reports a signalled child as 128 + signal
      r.signal = r.exit_code - 128;
      r.exit_code = -1;
    }
  } else if (WIFSIGNALED(status)) {
    r.signal = WTERMSIG(status);
  }
  r.out = read_text(tmp / "out");
  r.err = read_text(tmp / "err");
  return r;
}

CommandResult run_fingerforge(const std::string& args) { return run_command("'" + fingerforge_exe() + "' " + args); }

CommandResult run_fingerforge_in(const std::filesystem::path& dir, const std::string& args) {
  return run_command("cd '" + dir.string() + "' && '" + fingerforge_exe() + "' " + args);
}

}  // namespace fingerforge::test
