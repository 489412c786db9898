// SIL output: the time-series CSV, summary.json and the one-line summary.
#pragma once
#include <fstream>
#include <string>

#include "qc/sim/sil.hpp"

namespace qc::sim {

class CsvWriter {
 public:
  explicit CsvWriter(const std::string& path);  // throws std::runtime_error if it cannot open
  void write(const SilSample& s);

 private:
  std::ofstream f_;
};

std::string summary_json(const SilConfig& cfg, const SilSummary& s);
void write_summary_json(const std::string& path, const SilConfig& cfg, const SilSummary& s);
std::string summary_line(const SilConfig& cfg, const SilSummary& s);

}  // namespace qc::sim
