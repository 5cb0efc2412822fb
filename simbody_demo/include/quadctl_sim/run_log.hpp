#pragma once
// RunLog: the per-tick CSV of a scenario run (log.csv, read by plot.py).
#include <map>
#include <string>
#include <vector>

#include "quadctl_sim/controller_interface.hpp"
#include "quadctl_sim/logger.hpp"
#include "quadctl_sim/simulation.hpp"

namespace quadctl_sim {

template <class ModelT>
class RunLog {
 public:
  static constexpr int L = ModelT::kLegs;
  static constexpr int nj = ModelT::nj;

  RunLog(const std::string& path, const std::vector<std::string>& stages) : stages_(stages) {
    for (const char* n : {"t", "ts", "cmd_vx", "cmd_vy", "cmd_wx", "cmd_wy", "cmd_wz", "cmd_gait", "has_ref",
                          "ref_x", "ref_y", "ref_z", "ref_roll", "ref_pitch", "ref_yaw", "ref_vx", "ref_vy", "ref_vz",
                          "ref_wx", "ref_wy", "ref_wz", "x", "y", "z", "roll", "pitch", "yaw", "vx", "vy", "vz",
                          "v_fwd", "v_lat", "wx", "wy", "wz", "com_x", "com_y", "com_z", "com_vx", "com_vy", "com_vz",
                          "ori_err", "gait", "qp_failed", "safe_mode", "push_fx", "push_fy", "push_fz", "ctrl_time",
                          "ctrl_total_time", "fz_sum", "integ_steps", "integ_realizations", "safety_reason",
                          "est_joint_damping", "est_joint_coulomb", "est_vx", "est_vy", "est_vz"})
      col(n);
    for (int l = 0; l < L; ++l) {
      const std::string p = legName(l);
      for (const char* f : {"_ref_x", "_ref_y", "_ref_z", "_x", "_y", "_z", "_fref_x", "_fref_y", "_fref_z", "_f_x",
                            "_f_y", "_f_z", "_stance_ref", "_contact", "_phase", "_fwbc_x", "_fwbc_y", "_fwbc_z"})
        col(p + f);
    }
    for (int i = 0; i < nj; ++i) col("tau_" + std::to_string(i));
    for (int i = 0; i < nj; ++i) col("taudem_" + std::to_string(i));
    for (int i = 0; i < nj; ++i) col("q_" + std::to_string(i));
    for (size_t i = 0; i < stages_.size() && i < static_cast<size_t>(kMaxStages); ++i) col("stage_" + stages_[i]);
    if (!path.empty()) log_.open(path);
  }
  bool isOpen() const { return log_.isOpen(); }
  void set(const char* n, double v) { log_.set(c_[n], v); }

  /// Everything not set by name: feet, joints, stages; then writes the row.
  void finishRow(const SimMeasurement<ModelT>& mm, const ControllerOutput<ModelT>& out) {
    for (int l = 0; l < L; ++l) {
      const int base = c_[legName(l) + "_ref_x"];
      for (int a = 0; a < 3; ++a) {
        log_.set(base + a, out.foot_ref[l][a]);
        log_.set(base + 3 + a, mm.foot_pos[l][a]);
        log_.set(base + 6 + a, out.force_ref[l][a]);
        log_.set(base + 9 + a, mm.foot_force[l][a]);
      }
      log_.set(base + 12, out.stance_ref[l]);
      log_.set(base + 13, mm.contact[l]);
      log_.set(base + 14, out.phase[l]);
      for (int a = 0; a < 3; ++a) log_.set(base + 15 + a, out.force_wbc[l][a]);
    }
    for (int i = 0; i < nj; ++i) {
      log_.set(c_["tau_" + std::to_string(i)], mm.tau_applied[i]);
      log_.set(c_["taudem_" + std::to_string(i)], mm.tau_demanded[i]);
      log_.set(c_["q_" + std::to_string(i)], mm.q[7 + i]);
    }
    for (size_t i = 0; i < stages_.size() && i < static_cast<size_t>(kMaxStages); ++i)
      log_.set(c_["stage_" + stages_[i]], out.stage_time[i]);
    // The controller's mean identified joint friction (NaN without one).
    log_.set(c_["est_joint_damping"], out.estimates[0]);
    log_.set(c_["est_joint_coulomb"], out.estimates[1]);
    log_.writeRow();
  }
  void close() { log_.close(); }

 private:
  static std::string legName(int l) {
    static const char* n[4] = {"FL", "FR", "RL", "RR"};
    return L == 4 ? n[l] : ("L" + std::to_string(l));
  }
  void col(const std::string& n) { c_[n] = log_.addColumn(n); }

  CsvLogger log_;
  std::map<std::string, int> c_;
  std::vector<std::string> stages_;
};

}  // namespace quadctl_sim
