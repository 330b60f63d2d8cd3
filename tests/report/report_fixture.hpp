#pragma once
// The demo run the report tests look at, made once per build of the executable: ctest runs
// every test in its own process (and two at a time), so the run is kept in the build tree
// under a lock and redone whenever the fingerforge executable changes.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cairo.h>

#include <filesystem>
#include <string>

#include "fingerforge/design/job.hpp"
#include "fingerforge/part/readers.hpp"
#include "support/support.hpp"

#ifndef FINGERFORGE_REPORT_DEMO_DIR
#error "FINGERFORGE_REPORT_DEMO_DIR must name the folder for the shared demo run"
#endif
#ifndef FINGERFORGE_EXE_DEFAULT
#error "FINGERFORGE_EXE_DEFAULT must name the fingerforge executable"
#endif

namespace fingerforge::test {

// A 70 × 50 mm plate and an 18 × 14 mm puck (STL files written into dir/parts), 80 g each,
// on a 32 θ × 7 y_o grid (224 poses), with a finger that carries d_f up to 60 mm: d_f = 45
// spans more than the puck is wide, so that design has no feasible grasp on it.
inline Job plate_and_puck(const std::filesystem::path& dir, std::vector<double> d_f, Method method) {
  std::filesystem::create_directories(dir / "parts");
  write_stl_binary(extrude_polygon(rectangle_polygon(70, 50), 0, 12), dir / "parts" / "plate.stl");
  write_stl_binary(extrude_polygon(ellipse_polygon(18, 14, 120), 0, 10), dir / "parts" / "puck.stl");
  Job job;
  job.method = method;
  job.path = dir / "job.yaml";
  job.finger.d_f = std::move(d_f);
  job.finger.shape.base_length = 70;
  job.grasp_space.theta = {0.0, 6.2, 0.2};  // 32 angles
  job.grasp_space.y_o = {-6, 6, 2};         // 7 offsets: 224 poses
  for (const char* n : {"plate", "puck"}) {
    PartSpec p;
    p.name = n;
    p.file = dir / "parts" / (std::string(n) + ".stl");
    p.mass_g = 80;
    job.parts.push_back(p);
  }
  return job;
}

// Equal bytes, or where the first difference is (without printing megabytes).
inline ::testing::AssertionResult same_bytes(const std::string& a, const std::string& b) {
  if (a == b) return ::testing::AssertionSuccess();
  std::size_t i = 0;
  while (i < a.size() && i < b.size() && a[i] == b[i]) ++i;
  const std::size_t from = i > 80 ? i - 80 : 0;
  return ::testing::AssertionFailure() << "sizes " << a.size() << " and " << b.size() << ", first difference at byte "
                                       << i << ":\n  " << a.substr(from, 160) << "\nvs\n  " << b.substr(from, 160);
}

// The executable's identity: path, size and modification time.
inline std::string exe_stamp() {
  const char* env = std::getenv("FINGERFORGE_EXE");
  const std::string exe = env && *env ? env : FINGERFORGE_EXE_DEFAULT;
  struct stat st {};
  if (stat(exe.c_str(), &st) != 0) return exe + " missing";
  return exe + " " + std::to_string(st.st_size) + " " + std::to_string(st.st_mtim.tv_sec) + "." +
         std::to_string(st.st_mtim.tv_nsec);
}

// OUT of `fingerforge demo --out OUT`, its report included; fails the test when the demo fails.
inline std::filesystem::path demo_dir() {
  namespace fs = std::filesystem;
  const fs::path dir = FINGERFORGE_REPORT_DEMO_DIR;
  fs::create_directories(dir.parent_path());
  const std::string lock_path = dir.string() + ".lock";
  const int fd = ::open(lock_path.c_str(), O_CREAT | O_RDWR, 0644);
  EXPECT_GE(fd, 0) << lock_path;
  if (fd >= 0) ::flock(fd, LOCK_EX);
  const fs::path stamp = dir / ".stamp";
  const std::string want = exe_stamp();
  if (!(fs::exists(stamp) && read_text(stamp) == want && fs::exists(dir / "report.html"))) {
    std::error_code ec;
    fs::remove_all(dir, ec);
    const CommandResult r = run_fingerforge("demo --out '" + dir.string() + "'");
    EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
    if (r.exit_code == 0) write_text(stamp, want);
  }
  if (fd >= 0) {
    ::flock(fd, LOCK_UN);
    ::close(fd);
  }
  return dir;
}

// A PNG read back with Cairo; null (and a test failure) when it does not decode.
struct Png {
  cairo_surface_t* s = nullptr;
  explicit Png(const std::filesystem::path& p) {
    s = cairo_image_surface_create_from_png(p.c_str());
    if (cairo_surface_status(s) != CAIRO_STATUS_SUCCESS) {
      ADD_FAILURE() << p << ": " << cairo_status_to_string(cairo_surface_status(s));
      cairo_surface_destroy(s);
      s = nullptr;
    }
  }
  ~Png() {
    if (s) cairo_surface_destroy(s);
  }
  Png(const Png&) = delete;
  Png& operator=(const Png&) = delete;
  [[nodiscard]] int width() const { return s ? cairo_image_surface_get_width(s) : 0; }
  [[nodiscard]] int height() const { return s ? cairo_image_surface_get_height(s) : 0; }
  // (r, g, b) 0–255 at pixel (x, y).
  [[nodiscard]] std::array<int, 3> at(int x, int y) const {
    const auto* row = reinterpret_cast<const std::uint32_t*>(cairo_image_surface_get_data(s) +
                                                             static_cast<std::ptrdiff_t>(y) * cairo_image_surface_get_stride(s));
    const std::uint32_t p = row[x];
    return {static_cast<int>((p >> 16) & 255), static_cast<int>((p >> 8) & 255), static_cast<int>(p & 255)};
  }
};

}  // namespace fingerforge::test
