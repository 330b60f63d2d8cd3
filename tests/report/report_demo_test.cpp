// The report of the demo run (issue 5 items 1–5): every figure for every part and design,
// PNGs that decode at their size, contact markers where the stored contacts project, a
// self-contained page, byte-identical re-draws, and the CLI around it.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <cstring>
#include <set>
#include <sstream>

#include "fingerforge/report/report.hpp"
#include "report_fixture.hpp"

#ifdef FINGERFORGE_HAVE_OCCT
namespace fingerforge {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using test::demo_dir;
using test::read_text;
using test::run_fingerforge;

struct Demo {
  fs::path dir;
  json result;
  report::ReportData data;
  std::vector<report::Figure> figures;
};

const Demo& demo() {
  static const Demo d = [] {
    Demo x;
    x.dir = demo_dir();
    x.result = json::parse(read_text(x.dir / "result.json"));
    const auto db = store::ResultsStore::open(x.dir / "fingerforge.db");
    x.data = report::load_report_data(*db);
    x.figures = report::report_figures(x.data);
    return x;
  }();
  return d;
}

// The shared demo run: the browser test's fixture runs this one.
TEST(ReportDemo, Generate) {
  const fs::path dir = demo_dir();
  EXPECT_TRUE(fs::exists(dir / "report.html"));
  EXPECT_TRUE(fs::exists(dir / "figures" / "fs_vs_df.png"));
}

TEST(ReportDemo, FiguresForEveryPartAndDesign) {
  const Demo& d = demo();
  const json& parts = d.result.at("parts");
  const json& designs = d.result.at("designs");
  ASSERT_EQ(parts.size(), 5u);
  ASSERT_EQ(designs.size(), 15u);
  std::set<std::string> names;
  for (const report::Figure& f : d.figures) names.insert(f.name);
  std::vector<std::string> want = {"fs_vs_df", "measures", "sensitivity"};
  for (const json& p : parts) {
    const std::string stem = report::file_stem(p.at("name").get<std::string>());
    want.push_back("chosen_" + stem);
    for (const json& ds : designs) {
      const std::string df = report::d_f_stem(ds.at("d_f").get<double>());
      want.push_back("grasp_" + stem + "_df" + df);
      want.push_back("map_" + stem + "_df" + df);
    }
  }
  EXPECT_EQ(want.size(), 3u + 5u + 5u * 15u * 2u);
  for (const std::string& n : want) {
    EXPECT_TRUE(names.count(n)) << n << " is not among the report's figures";
    const fs::path svg = d.dir / "figures" / (n + ".svg");
    ASSERT_TRUE(fs::exists(svg)) << svg;
    EXPECT_GT(fs::file_size(svg), 1000u) << svg;
    // PNG files for the headline figures only: the 14 above the "every design" section and
    // the chosen design's five maps, not the other 145 of that section.
    const fs::path png = d.dir / "figures" / (n + ".png");
    EXPECT_EQ(fs::exists(png), report::is_headline_figure(d.data, n)) << png;
    if (fs::exists(png)) {
      EXPECT_GT(fs::file_size(png), 1000u) << png;
    }
  }
  std::size_t headline = 0;
  for (const report::Figure& f : d.figures) headline += report::is_headline_figure(d.data, f.name) ? 1 : 0;
  EXPECT_EQ(headline, 3u + 5u + 5u + (d.figures.size() - want.size()));
  // figures.pdf only with design --pdf.
  EXPECT_FALSE(fs::exists(d.dir / "figures" / "figures.pdf"));
}

TEST(ReportDemo, PngsDecodeWithTheirSize) {
  const Demo& d = demo();
  for (const report::Figure& f : d.figures) {
    if (!report::is_headline_figure(d.data, f.name)) continue;
    const test::Png png(d.dir / "figures" / (f.name + ".png"));
    EXPECT_EQ(png.width(), std::lround(f.width * report::kPngScale)) << f.name;
    EXPECT_EQ(png.height(), std::lround(f.height * report::kPngScale)) << f.name;
    // And the SVG says the same size in points.
    const std::string svg = read_text(d.dir / "figures" / (f.name + ".svg"));
    char size[96];
    std::snprintf(size, sizeof size, "width=\"%gpt\" height=\"%gpt\"", f.width, f.height);
    EXPECT_NE(svg.find(size), std::string::npos) << f.name << ": " << size;
    EXPECT_NE(svg.rfind("</svg>"), std::string::npos) << f.name;
  }
}

// The contact markers are where the contacts of result.json project through the panel's
// frame-O view, and nowhere else inside the plot.
TEST(ReportDemo, ContactMarkersWhereTheContactsProject) {
  const Demo& d = demo();
  const json& designs = d.result.at("designs");
  const report::Rgb m = report::kContactMarker;
  const int mr = static_cast<int>(std::lround(m.r * 255)), mg = static_cast<int>(std::lround(m.g * 255)),
            mb = static_cast<int>(std::lround(m.b * 255));
  auto is_marker = [&](const std::array<int, 3>& c) {
    return std::abs(c[0] - mr) <= 6 && std::abs(c[1] - mg) <= 6 && std::abs(c[2] - mb) <= 6;
  };
  test::TempDir tmp("ff-report");
  std::size_t panels = 0, contacts = 0;
  for (const report::Figure& f : d.figures) {
    if (f.panels.empty()) continue;
    // The file where there is one, else the same drawing at the same scale.
    const fs::path file = d.dir / "figures" / (f.name + ".png");
    if (!fs::exists(file)) test::write_text(tmp / (f.name + ".png"), report::render_png(f));
    const test::Png png(fs::exists(file) ? file : tmp / (f.name + ".png"));
    ASSERT_TRUE(png.s) << f.name;
    const double k = report::kPngScale;
    for (const report::GraspPanel& P : f.panels) {
      const json& g = designs.at(P.design).at("parts").at(P.part).at(P.worst ? "worst" : "best");
      ASSERT_EQ(P.has_grasp, !g.is_null()) << f.name;
      if (g.is_null()) continue;
      ++panels;
      std::vector<Vec2> px;
      for (const json& c : g.at("contacts")) {
        const Vec2 p = P.map.to_pt(c.at("p").at(0).get<double>(), c.at("p").at(1).get<double>()) * k;
        px.push_back(p);
        ++contacts;
        // The marker's centre pixel, and a ring of pixels well inside it.
        const int cx = static_cast<int>(std::floor(p.x())), cy = static_cast<int>(std::floor(p.y()));
        int hits = 0, tried = 0;
        for (int dy = -3; dy <= 3; ++dy) {
          for (int dx = -3; dx <= 3; ++dx) {
            ++tried;
            hits += is_marker(png.at(cx + dx, cy + dy)) ? 1 : 0;
          }
        }
        EXPECT_GE(hits, tried - 4) << f.name << (P.worst ? " worst" : " best") << ": no marker at (" << cx << ", " << cy
                                   << ") px for contact " << c.dump();
      }
      // No marker colour elsewhere in the plot box.
      const double r_out = (report::kContactMarkerRadius + 1.5) * k;
      int stray = 0;
      for (int y = static_cast<int>(P.box_v * k) + 1; y < static_cast<int>((P.box_v + P.box_h) * k) - 1; ++y) {
        for (int x = static_cast<int>(P.box_u * k) + 1; x < static_cast<int>((P.box_u + P.box_w) * k) - 1; ++x) {
          if (!is_marker(png.at(x, y))) continue;
          bool near = false;
          for (const Vec2& c : px) near = near || (Vec2(x + 0.5, y + 0.5) - c).norm() <= r_out;
          stray += near ? 0 : 1;
        }
      }
      EXPECT_EQ(stray, 0) << f.name << (P.worst ? " worst" : " best") << ": marker-coloured pixels away from the contacts";
    }
  }
  // The chosen design's five best grasps and best/worst for every (part, design) with grasps.
  EXPECT_GE(panels, 5u + 5u * 15u);
  EXPECT_EQ(contacts, 3 * panels);
}

// The view is a similarity of frame O: distances between contacts scale by one factor.
TEST(ReportDemo, GraspPanelsDrawFrameOToScale) {
  const Demo& d = demo();
  for (const report::Figure& f : d.figures) {
    for (const report::GraspPanel& P : f.panels) {
      const Vec2 o = P.map.to_pt(0, 0), x = P.map.to_pt(10, 0), y = P.map.to_pt(0, 10);
      EXPECT_NEAR((x - o).norm(), (y - o).norm(), 1e-9) << f.name;
      EXPECT_LT(y.y(), o.y()) << f.name << ": +y of frame O must point up the page";
      // The whole section lies inside the plot box.
      for (const auto& s : d.data.parts[P.part].section) {
        for (int e = 0; e < 2; ++e) {
          const Vec2 q = P.map.to_pt(s[2 * e], s[2 * e + 1]);
          EXPECT_GE(q.x(), P.box_u) << f.name;
          EXPECT_LE(q.x(), P.box_u + P.box_w) << f.name;
          EXPECT_GE(q.y(), P.box_v) << f.name;
          EXPECT_LE(q.y(), P.box_v + P.box_h) << f.name;
        }
      }
    }
  }
}

// Every resource of report.html is a data: URI; nothing reaches out.
TEST(ReportDemo, ReportIsSelfContained) {
  const std::string html = read_text(demo().dir / "report.html");
  ASSERT_GT(html.size(), 100000u);
  // Every attribute that can fetch something (std::regex recurses too deep on megabytes).
  std::size_t data_uris = 0, attributes = 0;
  for (const char* name : {" src=\"", " href=\"", " poster=\"", " data=\"", " action=\"", " srcset=\""}) {
    for (std::size_t at = html.find(name); at != std::string::npos; at = html.find(name, at + 1)) {
      const std::string v = html.substr(at + std::strlen(name), 60);
      ++attributes;
      EXPECT_TRUE(v.rfind("data:", 0) == 0 || v.rfind('#', 0) == 0) << name << v;
      data_uris += v.rfind("data:", 0) == 0 ? 1 : 0;
    }
  }
  EXPECT_GT(attributes, data_uris);  // the in-page links
  // The chosen design's maps appear twice; the finger preview once.
  EXPECT_EQ(data_uris, demo().figures.size() + 5 + 1);
  for (const char* never : {"url(", "<link", "@import", "http://", "https://", "<iframe", "<object", "<embed"}) {
    EXPECT_EQ(html.find(never), std::string::npos) << never;
  }
  for (std::size_t at = html.find("<script"); at != std::string::npos; at = html.find("<script", at + 1)) {
    EXPECT_EQ(html.substr(at, 8), "<script>") << "a script with attributes (src?)";
  }
}

// The header names the chosen design, the provenance and the settings; the tables are there.
TEST(ReportDemo, ReportShowsTheAnswerProvenanceAndTables) {
  const Demo& d = demo();
  const std::string html = read_text(d.dir / "report.html");
  const double d_f = d.result.at("chosen").at("d_f").get<double>();
  char chosen[64];
  std::snprintf(chosen, sizeof chosen, "d<sub>f</sub> = %g mm</b>", d_f);
  EXPECT_NE(html.find(chosen), std::string::npos);
  const json& prov = d.result.at("provenance");
  EXPECT_NE(html.find("git " + prov.at("git_revision").get<std::string>()), std::string::npos);
  EXPECT_NE(html.find("started " + prov.at("started").get<std::string>()), std::string::npos);
  EXPECT_NE(html.find("seed " + std::to_string(prov.at("seed").get<std::uint64_t>())), std::string::npos);
  EXPECT_NE(html.find("<code>quality.weights.fc</code>"), std::string::npos);
  EXPECT_NE(html.find("<code>grasp_space.depth</code> = 5 mm"), std::string::npos);
  EXPECT_NE(html.find("paper Table 4"), std::string::npos);
  EXPECT_NE(html.find("paper Table 13"), std::string::npos);
  EXPECT_NE(html.find("No warnings were raised while loading the parts."), std::string::npos);
  for (const json& p : d.result.at("parts")) EXPECT_NE(html.find(p.at("name").get<std::string>()), std::string::npos);
  // The provenance is one line, the only one that names the run, the dates and the store.
  std::size_t lines = 0;
  std::istringstream in(html);
  for (std::string line; std::getline(in, line);) {
    if (line.find(prov.at("started").get<std::string>()) != std::string::npos) ++lines;
  }
  EXPECT_EQ(lines, 1u);
}

// Re-drawing the same run gives the same bytes in every file.
TEST(ReportDemo, RedrawIsByteIdentical) {
  const Demo& d = demo();
  test::TempDir tmp("ff-report");
  for (const char* out : {"a", "b"}) {
    const auto r = run_fingerforge("report '" + (d.dir / "fingerforge.db").string() + "' --out '" + (tmp / out).string() + "'");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.out.find("report.html"), std::string::npos) << r.out;
  }
  EXPECT_TRUE(test::same_bytes(read_text(tmp / "a" / "report.html"), read_text(tmp / "b" / "report.html")));
  EXPECT_TRUE(test::same_bytes(read_text(tmp / "a" / "report.html"), read_text(d.dir / "report.html")));
  std::size_t n = 0;
  for (const auto& e : fs::directory_iterator(d.dir / "figures")) {
    const std::string name = e.path().filename().string();
    ++n;
    EXPECT_TRUE(test::same_bytes(read_text(tmp / "a" / "figures" / name), read_text(e.path()))) << name;
    EXPECT_TRUE(test::same_bytes(read_text(tmp / "b" / "figures" / name), read_text(e.path()))) << name;
  }
  std::size_t headline = 0;
  for (const report::Figure& f : d.figures) headline += report::is_headline_figure(d.data, f.name) ? 1 : 0;
  EXPECT_EQ(n, d.figures.size() + headline);
}

// report.html without its provenance paragraph (one line).
std::string without_provenance(const std::string& html) {
  const std::string open = "<p class=\"provenance\">";
  const std::size_t at = html.find(open);
  EXPECT_NE(at, std::string::npos);
  if (at == std::string::npos) return html;
  EXPECT_EQ(html.find(open, at + 1), std::string::npos) << "more than one provenance line";
  const std::size_t end = html.find('\n', at);
  return html.substr(0, at) + html.substr(end == std::string::npos ? html.size() : end + 1);
}

// The same job run again (another run in another store) gives the same report apart from
// the provenance line, and the same figures.
TEST(ReportDemo, RerunIsByteIdenticalApartFromProvenance) {
  const Demo& d = demo();
  test::TempDir tmp("ff-report");
  fs::copy_file(d.dir / "fingerforge.db", tmp / "copy.db");
  const auto r = run_fingerforge("design '" + (d.dir / "demo.yaml").string() + "' --out '" + (tmp / "out").string() +
                                 "' --db '" + (tmp / "copy.db").string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("report in " + (tmp / "out" / "report.html").string()), std::string::npos) << r.out;
  const std::string a = read_text(d.dir / "report.html"), b = read_text(tmp / "out" / "report.html");
  EXPECT_NE(a, b);  // run id, dates, store, reused rows
  EXPECT_TRUE(test::same_bytes(without_provenance(a), without_provenance(b)));
  for (const auto& e : fs::directory_iterator(d.dir / "figures")) {
    const std::string name = e.path().filename().string();
    if (name == "figures.pdf") continue;  // carries the run's date
    EXPECT_TRUE(test::same_bytes(read_text(tmp / "out" / "figures" / name), read_text(e.path()))) << name;
  }
}

std::string base64_of(const std::string& in) {
  static const char* t = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  std::size_t i = 0;
  for (; i + 2 < in.size(); i += 3) {
    const unsigned v = (static_cast<unsigned char>(in[i]) << 16) | (static_cast<unsigned char>(in[i + 1]) << 8) |
                       static_cast<unsigned char>(in[i + 2]);
    for (int k = 18; k >= 0; k -= 6) out += t[(v >> k) & 63];
  }
  if (i < in.size()) {
    unsigned v = static_cast<unsigned char>(in[i]) << 16;
    if (i + 1 < in.size()) v |= static_cast<unsigned char>(in[i + 1]) << 8;
    out += t[(v >> 18) & 63];
    out += t[(v >> 12) & 63];
    out += i + 1 < in.size() ? t[(v >> 6) & 63] : '=';
    out += '=';
  }
  return out;
}

// The report shows the finger preview the run wrote (issue 6), byte for byte, with the
// measured tip distance of fingers.json; a run with --no-fingers says so instead.
TEST(ReportDemo, ReportShowsTheFingerPreview) {
  const Demo& d = demo();
  const std::string html = read_text(d.dir / "report.html");
  const std::string png = read_text(d.dir / "fingers" / "preview.png");
  ASSERT_GT(png.size(), 1000u);
  const std::string open = "<figure id=\"fig-fingers\"><img alt=\"The two printable fingers of the chosen design\" "
                           "src=\"data:image/png;base64,";
  const std::size_t at = html.find(open);
  ASSERT_NE(at, std::string::npos);
  const std::size_t end = html.find('"', at + open.size());
  EXPECT_EQ(html.substr(at + open.size(), end - at - open.size()), base64_of(png));
  const json manifest = json::parse(read_text(d.dir / "fingers" / "fingers.json"));
  const double measured = manifest.at("fingers").at(1).at("measured_on_mesh").at("tip_distance_mm").get<double>();
  char line[96];
  std::snprintf(line, sizeof line, "tip distance %.4f mm", measured);
  EXPECT_NE(html.find(line, end), std::string::npos) << line;
  EXPECT_NEAR(measured, d.result.at("chosen").at("d_f").get<double>(), 0.01);

  test::TempDir tmp("ff-report");
  fs::copy_file(d.dir / "fingerforge.db", tmp / "copy.db");
  const auto r = run_fingerforge("design '" + (d.dir / "demo.yaml").string() + "' --out '" + (tmp / "out").string() +
                                 "' --db '" + (tmp / "copy.db").string() + "' --no-fingers");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string none = read_text(tmp / "out" / "report.html");
  EXPECT_EQ(none.find("id=\"fig-fingers\""), std::string::npos);
  EXPECT_NE(none.find("This run did not write the fingers"), std::string::npos);
}

TEST(ReportCli, DesignNoReportWritesNone) {
  const Demo& d = demo();
  test::TempDir tmp("ff-report");
  fs::copy_file(d.dir / "fingerforge.db", tmp / "copy.db");
  const auto r = run_fingerforge("design '" + (d.dir / "demo.yaml").string() + "' --out '" + (tmp / "out").string() +
                                 "' --db '" + (tmp / "copy.db").string() + "' --no-fingers --no-report");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_FALSE(fs::exists(tmp / "out" / "report.html"));
  EXPECT_FALSE(fs::exists(tmp / "out" / "figures"));
  EXPECT_EQ(r.out.find("report in"), std::string::npos) << r.out;
}

// figures.pdf only on request: design --pdf and report --pdf write it, a redraw without
// --pdf removes it (it is the report's own file), and --no-pdf is still accepted.
TEST(ReportCli, PdfOnlyWhenAsked) {
  const Demo& d = demo();
  test::TempDir tmp("ff-report");
  fs::copy_file(d.dir / "fingerforge.db", tmp / "copy.db");
  const auto r = run_fingerforge("design '" + (d.dir / "demo.yaml").string() + "' --out '" + (tmp / "out").string() +
                                 "' --db '" + (tmp / "copy.db").string() + "' --no-fingers --pdf");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const fs::path pdf = tmp / "out" / "figures" / "figures.pdf";
  ASSERT_TRUE(fs::exists(pdf));
  EXPECT_EQ(read_text(pdf).rfind("%PDF-", 0), 0u);
  const std::string db = "'" + (tmp / "copy.db").string() + "'", out = "'" + (tmp / "out").string() + "'";
  ASSERT_EQ(run_fingerforge("report " + db + " --out " + out).exit_code, 0);
  EXPECT_FALSE(fs::exists(pdf));
  ASSERT_EQ(run_fingerforge("report " + db + " --out " + out + " --pdf").exit_code, 0);
  EXPECT_TRUE(fs::exists(pdf));
  ASSERT_EQ(run_fingerforge("report " + db + " --out " + out + " --no-pdf").exit_code, 0);
  EXPECT_FALSE(fs::exists(pdf));
}

TEST(ReportCli, RedrawsAnEarlierRunById) {
  const Demo& d = demo();
  test::TempDir tmp("ff-report");
  fs::copy_file(d.dir / "fingerforge.db", tmp / "copy.db");
  // A second run in the store; --run 1 still draws the first.
  const auto r = run_fingerforge("design '" + (d.dir / "demo.yaml").string() + "' --out '" + (tmp / "out").string() +
                                 "' --db '" + (tmp / "copy.db").string() + "' --no-report");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto one = run_fingerforge("report '" + (tmp / "copy.db").string() + "' --run 1 --out '" + (tmp / "r1").string() + "'");
  ASSERT_EQ(one.exit_code, 0) << one.err;
  EXPECT_NE(one.out.find("report of run 1"), std::string::npos) << one.out;
  EXPECT_TRUE(test::same_bytes(without_provenance(read_text(tmp / "r1" / "report.html")), without_provenance(read_text(d.dir / "report.html"))));
  const auto latest = run_fingerforge("report '" + (tmp / "copy.db").string() + "' --out '" + (tmp / "r2").string() + "'");
  ASSERT_EQ(latest.exit_code, 0) << latest.err;
  EXPECT_NE(latest.out.find("report of run 2"), std::string::npos) << latest.out;
  EXPECT_TRUE(test::same_bytes(without_provenance(read_text(tmp / "r1" / "report.html")),
                               without_provenance(read_text(tmp / "r2" / "report.html"))));
}

TEST(ReportCli, ErrorsNameTheStoreTheRunAndThePath) {
  const Demo& d = demo();
  test::TempDir tmp("ff-report");
  const auto missing = run_fingerforge("report '" + (tmp / "none.db").string() + "' --out '" + (tmp / "o").string() + "'");
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.err.find("none.db: no results store there"), std::string::npos) << missing.err;
  EXPECT_FALSE(fs::exists(tmp / "none.db"));  // never created
  const std::string db = (d.dir / "fingerforge.db").string();
  const auto no_run = run_fingerforge("report '" + db + "' --run 999 --out '" + (tmp / "o").string() + "'");
  EXPECT_EQ(no_run.exit_code, 2);
  EXPECT_NE(no_run.err.find("run 999 does not exist"), std::string::npos) << no_run.err;
  // An output folder below a regular file (root ignores permission bits).
  test::write_text(tmp / "file", "x");
  const auto bad_out = run_fingerforge("report '" + db + "' --out '" + (tmp / "file" / "sub").string() + "'");
  EXPECT_EQ(bad_out.exit_code, 2);
  EXPECT_NE(bad_out.err.find("cannot create the report folder"), std::string::npos) << bad_out.err;
  const auto no_out = run_fingerforge("report '" + db + "'");
  EXPECT_NE(no_out.exit_code, 0);
}

}  // namespace
}  // namespace fingerforge
#endif  // FINGERFORGE_HAVE_OCCT
