# The report (issue 5): figures and report.html drawn from the results store alone
# (CONVENTIONS: report → store, core; report ↛ design). Cairo draws SVG, PNG and PDF.
# zlib writes the PNGs (faster than Cairo's libpng defaults; see render.cpp).
find_package(ZLIB REQUIRED)
fingerforge_module(report
  data.cpp
  canvas.cpp
  render.cpp
  figures_grasp.cpp
  figures_charts.cpp
  figures_validation.cpp
  html.cpp
  report.cpp
)
target_link_libraries(fingerforge_report PUBLIC fingerforge_store fingerforge_core
                      PRIVATE nlohmann_json::nlohmann_json PkgConfig::CAIRO ZLIB::ZLIB TBB::tbb)
