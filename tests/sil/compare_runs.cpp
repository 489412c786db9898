// compare_runs A.csv B.csv TOL_POS TOL_ANGLE: max |difference| of x, y, z and phi, theta, psi
// between two sim_host time series (same sampling). Prints the figures; exit 1 if above a tolerance.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace {
std::vector<std::vector<double>> read(const char* path, std::vector<std::string>& header) {
  std::ifstream f(path);
  std::string line;
  std::vector<std::vector<double>> rows;
  if (!std::getline(f, line)) return rows;
  std::stringstream hs(line);
  for (std::string h; std::getline(hs, h, ',');) header.push_back(h);
  while (std::getline(f, line)) {
    std::vector<double> r;
    std::stringstream ls(line);
    for (std::string v; std::getline(ls, v, ',');) r.push_back(std::strtod(v.c_str(), nullptr));
    rows.push_back(r);
  }
  return rows;
}
}  // namespace

int main(int argc, char** argv) {
  if (argc != 5) {
    std::fprintf(stderr, "usage: compare_runs A.csv B.csv TOL_POS TOL_ANGLE\n");
    return 2;
  }
  std::vector<std::string> ha, hb;
  const auto a = read(argv[1], ha), b = read(argv[2], hb);
  if (a.empty() || a.size() != b.size() || ha != hb) {
    std::fprintf(stderr, "compare_runs: the runs differ in shape (%zu vs %zu rows)\n", a.size(), b.size());
    return 1;
  }
  const double tol[2] = {std::atof(argv[3]), std::atof(argv[4])};
  const char* cols[2][3] = {{"x", "y", "z"}, {"phi", "theta", "psi"}};
  int rc = 0;
  for (int g = 0; g < 2; ++g) {
    double worst = 0;
    for (const char* c : cols[g]) {
      std::size_t k = 0;
      while (k < ha.size() && ha[k] != c) ++k;
      for (std::size_t i = 0; i < a.size(); ++i) worst = std::fmax(worst, std::fabs(a[i][k] - b[i][k]));
    }
    std::printf("max |difference| of %s: %.3g (tolerance %.3g)\n", g == 0 ? "position [m]" : "angles [rad]", worst,
                tol[g]);
    if (!(worst <= tol[g])) rc = 1;
  }
  return rc;
}
