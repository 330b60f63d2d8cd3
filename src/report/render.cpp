// SVG, PNG and PDF from one drawing routine per figure.
#include <cairo-pdf.h>
#include <cairo-svg.h>
#include <cairo.h>
#include <zlib.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstdio>
#include <map>
#include <string_view>

#include "fingerforge/report/data.hpp"

#include "canvas.hpp"
#include "fingerforge/core/error.hpp"
#include "fingerforge/report/figure.hpp"

namespace fingerforge::report {

namespace {

cairo_status_t append(void* closure, const unsigned char* data, unsigned int length) {
  static_cast<std::string*>(closure)->append(reinterpret_cast<const char*>(data), length);
  return CAIRO_STATUS_SUCCESS;
}

void check(cairo_status_t st, const std::string& what) {
  if (st != CAIRO_STATUS_SUCCESS) throw InputError(what + ": Cairo failed: " + cairo_status_to_string(st));
}

void paint(const Figure& f, cairo_t* cr) {
  // Unhinted outlines and metrics, grey antialiasing: the same glyphs at any scale, on any
  // surface, whatever fonts the process used before.
  cairo_font_options_t* fo = cairo_font_options_create();
  cairo_font_options_set_antialias(fo, CAIRO_ANTIALIAS_GRAY);
  cairo_font_options_set_hint_style(fo, CAIRO_HINT_STYLE_NONE);
  cairo_font_options_set_hint_metrics(fo, CAIRO_HINT_METRICS_OFF);
  cairo_set_font_options(cr, fo);
  cairo_font_options_destroy(fo);
  draw::background(cr, f.width, f.height);
  cairo_save(cr);
  f.draw(cr);
  cairo_restore(cr);
  check(cairo_status(cr), "figure " + f.name);
}

void put32(std::string& s, std::uint32_t v) {
  for (int k = 3; k >= 0; --k) s += static_cast<char>((v >> (8 * k)) & 0xff);
}

void chunk(std::string& png, const char type[4], const std::string& data) {
  put32(png, static_cast<std::uint32_t>(data.size()));
  std::string body(type, 4);
  body += data;
  png += body;
  put32(png, static_cast<std::uint32_t>(
                 crc32(0L, reinterpret_cast<const Bytef*>(body.data()), static_cast<uInt>(body.size()))));
}

// An RGB24 image surface as an 8-bit RGB PNG. Cairo's own writer (libpng defaults) spends
// most of a report's time in its adaptive filtering; the Up filter on every row with zlib at
// level 3 is about four times as fast here (and twice as fast as Paeth at zlib's default
// level), for files about 15 % larger than Paeth's (docs/performance.md, the report).
std::string encode_png(cairo_surface_t* s) {
  cairo_surface_flush(s);
  const int w = cairo_image_surface_get_width(s), h = cairo_image_surface_get_height(s);
  const int stride = cairo_image_surface_get_stride(s);
  const unsigned char* data = cairo_image_surface_get_data(s);
  const std::size_t row_bytes = 3 * static_cast<std::size_t>(w);
  std::vector<unsigned char> raw(static_cast<std::size_t>(h) * (row_bytes + 1));
  std::vector<unsigned char> prev(row_bytes, 0), cur(row_bytes);
  for (int y = 0; y < h; ++y) {
    const auto* px = reinterpret_cast<const std::uint32_t*>(data + static_cast<std::size_t>(y) * stride);
    for (int x = 0; x < w; ++x) {
      cur[3 * x] = static_cast<unsigned char>(px[x] >> 16);
      cur[3 * x + 1] = static_cast<unsigned char>(px[x] >> 8);
      cur[3 * x + 2] = static_cast<unsigned char>(px[x]);
    }
    unsigned char* out = &raw[static_cast<std::size_t>(y) * (row_bytes + 1)];
    out[0] = 2;  // Up
    for (std::size_t i = 0; i < row_bytes; ++i) out[i + 1] = static_cast<unsigned char>(cur[i] - prev[i]);
    std::swap(prev, cur);
  }
  z_stream z{};
  if (deflateInit2(&z, 3, Z_DEFLATED, 15, 9, Z_DEFAULT_STRATEGY) != Z_OK) {
    throw InputError("PNG: zlib could not start");
  }
  std::string idat(deflateBound(&z, static_cast<uLong>(raw.size())), '\0');
  z.next_in = raw.data();
  z.avail_in = static_cast<uInt>(raw.size());
  z.next_out = reinterpret_cast<Bytef*>(idat.data());
  z.avail_out = static_cast<uInt>(idat.size());
  const int rc = deflate(&z, Z_FINISH);
  idat.resize(z.total_out);
  deflateEnd(&z);
  if (rc != Z_STREAM_END) throw InputError("PNG: zlib could not compress the image");
  std::string png("\x89PNG\r\n\x1a\n", 8);
  std::string ihdr;
  put32(ihdr, static_cast<std::uint32_t>(w));
  put32(ihdr, static_cast<std::uint32_t>(h));
  ihdr += std::string("\x08\x02\x00\x00\x00", 5);  // 8-bit RGB, deflate, adaptive filters, no interlace
  chunk(png, "IHDR", ihdr);
  chunk(png, "IDAT", idat);
  chunk(png, "IEND", "");
  return png;
}

}  // namespace

// Cairo numbers the SVG's surfaces, patterns and clip paths from per-process counters, so
// the same figure drawn later in a process, or in another one, gets other ids. Renumber
// every such id in order of first appearance. One pass over the text: an id is one of the
// words below followed by digits, right after '"' or '#' ("id=\"surface12\"",
// "#surface12", "url(#clip3)"); the test checks it against std::regex on every figure.
std::string normalize_svg_ids(const std::string& svg) {
  static constexpr std::string_view kWords[] = {"surface", "pattern", "clip",   "mask",  "image",
                                                "source",  "linear",  "radial", "filter"};
  std::map<std::string, std::string, std::less<>> renamed;
  std::map<std::string_view, int> next;
  std::string out;
  out.reserve(svg.size());
  const std::string_view s(svg);
  std::size_t last = 0;
  for (std::size_t pos = 1; pos < s.size(); ++pos) {
    const char before = s[pos - 1];
    if (before != '"' && before != '#') continue;
    for (const std::string_view w : kWords) {
      if (s.compare(pos, w.size(), w) != 0) continue;
      std::size_t end = pos + w.size();
      while (end < s.size() && s[end] >= '0' && s[end] <= '9') ++end;
      if (end == pos + w.size()) break;
      out.append(svg, last, pos - last);
      const std::string_view key = s.substr(pos, end - pos);
      auto r = renamed.find(key);
      if (r == renamed.end()) r = renamed.emplace(std::string(key), std::string(w) + std::to_string(++next[w])).first;
      out += r->second;
      last = end;
      pos = end - 1;
      break;
    }
  }
  out.append(svg, last, std::string::npos);
  return out;
}

std::string render_svg(const Figure& f) {
  std::string out;
  cairo_surface_t* s = cairo_svg_surface_create_for_stream(append, &out, f.width, f.height);
  cairo_svg_surface_restrict_to_version(s, CAIRO_SVG_VERSION_1_1);
  cairo_svg_surface_set_document_unit(s, CAIRO_SVG_UNIT_PT);
  cairo_t* cr = cairo_create(s);
  paint(f, cr);
  cairo_destroy(cr);
  cairo_surface_finish(s);
  check(cairo_surface_status(s), "figure " + f.name + " (SVG)");
  cairo_surface_destroy(s);
  return normalize_svg_ids(out);
}

std::string render_png(const Figure& f, double scale) {
  const int w = static_cast<int>(std::lround(f.width * scale));
  const int h = static_cast<int>(std::lround(f.height * scale));
  cairo_surface_t* s = cairo_image_surface_create(CAIRO_FORMAT_RGB24, w, h);
  cairo_t* cr = cairo_create(s);
  cairo_scale(cr, scale, scale);
  paint(f, cr);
  cairo_destroy(cr);
  check(cairo_surface_status(s), "figure " + f.name + " (PNG)");
  std::string out = encode_png(s);
  cairo_surface_destroy(s);
  return out;
}

std::string render_pdf(const std::vector<const Figure*>& figures, const std::string& date) {
  std::string out;
  const double w0 = figures.empty() ? 100 : figures.front()->width;
  const double h0 = figures.empty() ? 100 : figures.front()->height;
  cairo_surface_t* s = cairo_pdf_surface_create_for_stream(append, &out, w0, h0);
  cairo_pdf_surface_set_metadata(s, CAIRO_PDF_METADATA_TITLE, "fingerforge report figures");
  cairo_pdf_surface_set_metadata(s, CAIRO_PDF_METADATA_CREATOR, "fingerforge");
  if (!date.empty()) {
    cairo_pdf_surface_set_metadata(s, CAIRO_PDF_METADATA_CREATE_DATE, date.c_str());
    cairo_pdf_surface_set_metadata(s, CAIRO_PDF_METADATA_MOD_DATE, date.c_str());
  }
  cairo_t* cr = cairo_create(s);
  for (const Figure* f : figures) {
    cairo_pdf_surface_set_size(s, f->width, f->height);
    paint(*f, cr);
    cairo_show_page(cr);
  }
  cairo_destroy(cr);
  cairo_surface_finish(s);
  check(cairo_surface_status(s), "figures (PDF)");
  cairo_surface_destroy(s);
  return out;
}

std::string file_stem(const std::string& name) {
  std::string s;
  for (const char c : name) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '-' || c == '_';
    s += ok ? c : '_';
  }
  return s.empty() ? "_" : s;
}

// "d_{f} = 31 mm", and a design beyond d_f's parameters in the figures' markup.
namespace {
std::string fmt_g(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%g", v);
  return b;
}
}  // namespace

std::string record_stem(const DesignRecord& ds) { return ds.stem.empty() ? "df" + d_f_stem(ds.d_f) : ds.stem; }

std::string design_text(const DesignRecord& ds) {
  std::string s = ds.label.empty() ? "d_f = " + fmt_g(ds.d_f) + " mm" : ds.label;
  const std::string from = "d_f = ", to = "d_{f} = ";
  if (s.rfind(from, 0) == 0) s = to + s.substr(from.size());
  for (const auto& [a, b] : {std::pair<std::string, std::string>{"d_1 = ", "d_{1} = "}, {"h_t = ", "h_{t} = "}}) {
    const auto k = s.find(a);
    if (k != std::string::npos) s.replace(k, a.size(), b);
  }
  return s;
}

std::string d_f_stem(double d_f) { return stem_number(d_f); }

}  // namespace fingerforge::report
