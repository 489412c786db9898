// sim_host: one SIL flight. Writes DIR/timeseries.csv and DIR/summary.json, prints one line.
// Exit codes: 0 ok, 2 bad arguments, 3 the flight diverged or went non-finite, 4 output failed.
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <stdexcept>
#include <string>

#include "qc/sim/output.hpp"
#include "qc/sim/sil.hpp"

namespace {

const char* kUsage =
    "usage: sim_host [--scenario 1|2|3] [--params paper|flight]\n"
    "                [--controller nftsmc|ibs-smc|smc|smc+ndo]\n"
    "                [--baseline-bw W] [--baseline-eta ETA]\n"
    "                [--actuators ideal|rotors] [--rate-inner HZ] [--rate-outer HZ] [--pose-rate HZ]\n"
    "                [--duration S] [--seed K] [--plant-dt S] [--log-rate HZ]\n"
    "                [--scalar float|double] [--out DIR]\n"
    "                [--fault NAME] [--fault-start S] [--fault-duration S]\n";

double to_number(const std::string& flag, const std::string& v) {
  std::size_t used = 0;
  double x = 0;
  try {
    x = std::stod(v, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != v.size() || v.empty()) throw std::invalid_argument(flag + " expects a number, got '" + v + "'");
  return x;
}

}  // namespace

int main(int argc, char** argv) {
  qc::sim::SilConfig cfg;
  std::string out_dir = "out/sil";
  bool actuators_given = false;
  try {
    for (int i = 1; i < argc; ++i) {
      const std::string flag = argv[i];
      if (flag == "-h" || flag == "--help") {
        std::fputs(kUsage, stdout);
        return 0;
      }
      if (i + 1 >= argc) throw std::invalid_argument(flag + " needs a value");
      const std::string v = argv[++i];
      if (flag == "--scenario") {
        const double s = to_number(flag, v);
        if (s != 1 && s != 2 && s != 3) throw std::invalid_argument("--scenario must be 1, 2 or 3");
        cfg.scenario = int(s);
      } else if (flag == "--params") {
        if (v != "paper" && v != "flight") throw std::invalid_argument("--params must be paper or flight");
        cfg.params = v;
      } else if (flag == "--controller") {
        if (v != "nftsmc" && v != "ibs-smc" && v != "smc" && v != "smc+ndo")
          throw std::invalid_argument("--controller must be nftsmc, ibs-smc, smc or smc+ndo");
        cfg.controller = v;
      } else if (flag == "--baseline-bw") {
        cfg.baseline_bw = to_number(flag, v);
        if (!(cfg.baseline_bw > 0 && cfg.baseline_bw <= 200)) throw std::invalid_argument("--baseline-bw must be in (0, 200] rad/s");
      } else if (flag == "--baseline-eta") {
        cfg.baseline_eta = to_number(flag, v);
        if (!(cfg.baseline_eta > 0 && cfg.baseline_eta <= 100)) throw std::invalid_argument("--baseline-eta must be in (0, 100]");
      } else if (flag == "--actuators") {
        if (v != "ideal" && v != "rotors") throw std::invalid_argument("--actuators must be ideal or rotors");
        cfg.actuators = v == "ideal" ? qc::sim::ActuatorMode::Ideal : qc::sim::ActuatorMode::Rotors;
        actuators_given = true;
      } else if (flag == "--rate-inner") {
        cfg.rate_inner_hz = to_number(flag, v);
      } else if (flag == "--rate-outer") {
        cfg.rate_outer_hz = to_number(flag, v);
      } else if (flag == "--pose-rate") {
        cfg.pose_rate_hz = to_number(flag, v);
        if (!(cfg.pose_rate_hz > 0)) throw std::invalid_argument("--pose-rate must be > 0");
      } else if (flag == "--duration") {
        cfg.duration_s = to_number(flag, v);
      } else if (flag == "--seed") {
        const double s = to_number(flag, v);
        if (s < 0 || s != double(static_cast<unsigned long long>(s))) throw std::invalid_argument("--seed must be a non-negative integer");
        cfg.seed = static_cast<std::uint64_t>(s);
      } else if (flag == "--plant-dt") {
        cfg.plant_dt_s = to_number(flag, v);
        if (!(cfg.plant_dt_s >= 1e-6 && cfg.plant_dt_s <= 1e-2)) throw std::invalid_argument("--plant-dt must be in [1e-6, 1e-2] s");
      } else if (flag == "--log-rate") {
        cfg.log_rate_hz = to_number(flag, v);
        if (!(cfg.log_rate_hz > 0)) throw std::invalid_argument("--log-rate must be > 0");
      } else if (flag == "--scalar") {
        if (v != "float" && v != "double") throw std::invalid_argument("--scalar must be float or double");
        cfg.double_scalar = v == "double";
      } else if (flag == "--fault") {
        cfg.fault.kind = qc::sim::fault_by_name(v);
      } else if (flag == "--fault-start") {
        cfg.fault.start_s = to_number(flag, v);
        if (!(cfg.fault.start_s >= 0)) throw std::invalid_argument("--fault-start must be >= 0");
      } else if (flag == "--fault-duration") {
        cfg.fault.duration_s = to_number(flag, v);
        if (!(cfg.fault.duration_s >= 0)) throw std::invalid_argument("--fault-duration must be >= 0");
      } else if (flag == "--out") {
        out_dir = v;
      } else {
        throw std::invalid_argument("unknown option " + flag);
      }
    }
    if (!actuators_given) cfg.actuators = cfg.params == "paper" ? qc::sim::ActuatorMode::Ideal : qc::sim::ActuatorMode::Rotors;
    cfg.metric_window_s = {5.0, cfg.duration_s};
  } catch (const std::exception& e) {
    std::fprintf(stderr, "sim_host: %s\n%s", e.what(), kUsage);
    return 2;
  }

  qc::sim::SilSummary sum;
  try {
    std::filesystem::create_directories(out_dir);
    qc::sim::CsvWriter csv(out_dir + "/timeseries.csv");
    sum = qc::sim::run_sil(cfg, [&](const qc::sim::SilSample& s) { csv.write(s); });
    qc::sim::write_summary_json(out_dir + "/summary.json", cfg, sum);
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "sim_host: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "sim_host: cannot write output: %s\n", e.what());
    return 4;
  }
  std::printf("%s\n", qc::sim::summary_line(cfg, sum).c_str());
  if (sum.diverged || !sum.finite) {
    std::fprintf(stderr, "sim_host: flight DIVERGED at t = %.3f s (finite state: %s)\n", sum.diverged_at_s,
                 sum.finite ? "yes" : "no");
    return 3;
  }
  if (sum.lost_control_at_s >= 0 && cfg.fault.kind == qc::sim::FaultKind::None) {
    std::fprintf(stderr, "sim_host: flight DIVERGED: loss of control declared at t = %.3f s, motors stopped\n",
                 sum.lost_control_at_s);
    return 3;
  }
  return 0;
}
