#include <chrono>
#include <cstdio>
#include <map>
#include "fingerforge/report/report.hpp"
#include "fingerforge/store/store.hpp"
using namespace fingerforge;
using namespace fingerforge::report;
int main(int, char** argv) {
  auto db = store::ResultsStore::open(argv[1]);
  auto t0 = std::chrono::steady_clock::now();
  auto d = load_report_data(*db);
  auto t1 = std::chrono::steady_clock::now();
  auto figs = report_figures(d);
  auto t2 = std::chrono::steady_clock::now();
  std::printf("load %.3f figs %.3f (%zu)\n", std::chrono::duration<double>(t1-t0).count(), std::chrono::duration<double>(t2-t1).count(), figs.size());
  std::map<std::string, std::array<double,7>> acc;
  auto now=[]{return std::chrono::steady_clock::now();};
  auto sec=[](auto a, auto b){return std::chrono::duration<double>(b-a).count();};
  for (auto& f : figs) {
    std::string kind = f.name.substr(0, f.name.find('_'));
    auto a=now(); auto s=render_svg(f); auto b=now(); auto p=render_png(f,2.0); auto c=now(); auto q=render_png(f,1.0); auto e=now();
    auto& r=acc[kind]; r[0]+=sec(a,b); r[1]+=sec(b,c); r[2]+=sec(c,e); r[3]+=1; r[4]+=s.size(); r[5]+=p.size(); r[6]+=q.size();
  }
  for (auto& [k,r]:acc) std::printf("%-12s n=%3.0f svg %.3f png2 %.3f png1 %.3f  svg kB/fig %.0f png2 %.0f png1 %.0f\n", k.c_str(), r[3], r[0], r[1], r[2], r[4]/r[3]/1000, r[5]/r[3]/1000, r[6]/r[3]/1000);
}
