// pil_compare SIL_CSV PIL_LOG POS_TOL_M ATT_TOL_RAD MIN_ROWS
// Matches the PIL trajectory lines ("PIL t x y z phi theta psi") to sim_host's timeseries.csv
// rows by tick (t * 1000), prints the maximum differences, exits 0 if within tolerance.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

int main(int argc, char** argv) {
  if (argc != 6) {
    std::fprintf(stderr, "usage: pil_compare SIL_CSV PIL_LOG POS_TOL ATT_TOL MIN_ROWS\n");
    return 2;
  }
  const double pos_tol = std::atof(argv[3]), att_tol = std::atof(argv[4]);
  const long min_rows = std::atol(argv[5]);

  std::ifstream csv(argv[1]);
  std::string line;
  if (!std::getline(csv, line)) {
    std::fprintf(stderr, "pil_compare: cannot read %s\n", argv[1]);
    return 2;
  }
  std::vector<std::string> names;
  {
    std::stringstream ss(line);
    std::string c;
    while (std::getline(ss, c, ',')) names.push_back(c);
  }
  const char* want[7] = {"t", "x", "y", "z", "phi", "theta", "psi"};
  int col[7];
  for (int k = 0; k < 7; ++k) {
    col[k] = -1;
    for (std::size_t i = 0; i < names.size(); ++i)
      if (names[i] == want[k]) col[k] = int(i);
    if (col[k] < 0) {
      std::fprintf(stderr, "pil_compare: column %s missing in %s\n", want[k], argv[1]);
      return 2;
    }
  }
  std::map<long, std::vector<double>> sil;
  while (std::getline(csv, line)) {
    std::vector<double> v;
    std::stringstream ss(line);
    std::string c;
    while (std::getline(ss, c, ',')) v.push_back(std::atof(c.c_str()));
    std::vector<double> row(7);
    for (int k = 0; k < 7; ++k) row[k] = v.at(std::size_t(col[k]));
    sil[std::lround(row[0] * 1000.0)] = row;
  }

  std::ifstream pil(argv[2]);
  long rows = 0;
  double max_pos = 0, max_att = 0, t_pos = 0, t_att = 0;
  bool done = false, nonfinite = false;
  while (std::getline(pil, line)) {
    if (line.rfind("PIL_DONE", 0) == 0) done = true;
    if (line.rfind("PIL ", 0) != 0) continue;
    std::stringstream ss(line.substr(4));
    std::vector<double> p(7);
    for (auto& x : p) {
      std::string tok;
      ss >> tok;
      x = tok == "nan" ? std::nan("") : std::atof(tok.c_str());
    }
    const auto it = sil.find(std::lround(p[0] * 1000.0));
    if (it == sil.end()) continue;
    ++rows;
    for (int k = 1; k < 7; ++k) {
      const double d = std::fabs(p[k] - it->second[std::size_t(k)]);
      if (!std::isfinite(d)) nonfinite = true;
      if (k <= 3 && d > max_pos) { max_pos = d; t_pos = p[0]; }
      if (k >= 4 && d > max_att) { max_att = d; t_att = p[0]; }
    }
  }
  std::printf("pil_compare: %ld matched rows (need >= %ld), PIL_DONE %s\n", rows, min_rows, done ? "seen" : "MISSING");
  std::printf("pil_compare: max |position PIL - SIL| = %.3e m at t = %.2f s (tolerance %.1e m)\n", max_pos, t_pos, pos_tol);
  std::printf("pil_compare: max |attitude PIL - SIL| = %.3e rad at t = %.2f s (tolerance %.1e rad)\n", max_att, t_att, att_tol);
  const bool ok = done && !nonfinite && rows >= min_rows && max_pos <= pos_tol && max_att <= att_tol;
  std::printf("pil_compare: %s\n", ok ? "PASS" : "FAIL");
  return ok ? 0 : 1;
}
