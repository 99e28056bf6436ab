#include "tools/process/run_logger.hpp"

#include <utility>

namespace capstep::tools {

void RunLogger::write_samples(std::uint64_t up_to_cycle) {
  if (samples_ == nullptr)
    return;
  while (const telemetry::TelemetrySample *s = samples_->front()) {
    if (s->cycle > up_to_cycle)
      return;
    if (mcap_ != nullptr)
      mcap_->write_sample(*s);
    if (viz_ != nullptr)
      viz_->offer_sample(*s);
    samples_->pop();
  }
}

/// The parameter changes the loop applied in the cycle at `t_s`, one /events message each (in
/// run.mcap and on the live stream).
void RunLogger::write_param_changes(double t_s) {
  telemetry::ParamChange c;
  while (param_changes_ != nullptr && param_changes_->try_pop(c)) {
    char detail[128];
    std::snprintf(detail, sizeof detail, "%s = %.10g (was %.10g)", c.name.data(),
                  c.new_value, c.old_value);
    if (mcap_ != nullptr)
      mcap_->write_event("parameter", detail, t_s);
    if (viz_ != nullptr)
      viz_->offer_event("parameter", detail, t_s);
  }
}

void RunLogger::write(const LogRecord &e) {
  const control::CycleRecord &r = e.cycle;
  if (mcap_ != nullptr)
    mcap_->write_cycle(r, e.true_y_m, e.true_ydot_m_s);
  if (viz_ != nullptr)
    viz_->offer_cycle(r, e.true_y_m, e.true_ydot_m_s);
  if (r.flags & control::kCycleParamsApplied)
    write_param_changes(r.t_s);
  std::fprintf(file_,
               "%llu,%.6f,%.6f,%.6f,%.5f,%.5f,%.5f,%d,%.4f,%.4f,%.5f,%.5f,%.5f,"
               "%.5f,%u,%u,%u,"
               "%.3f,%.2f,%.2f,%.9f,%.9f\n",
               static_cast<unsigned long long>(r.cycle), r.t_s, double{r.y_m},
               double{r.ydot_m_s}, double{r.com_z_m}, double{r.roll_rad},
               double{r.pitch_rad}, r.support_sign, double{r.phase},
               double{r.T_s}, double{r.F_model_m}, double{r.step_size_m},
               double{r.correction_m}, double{r.apex_error_m},
               r.controller_case, r.flags, r.steps, double{r.push_n_s},
               double{r.latency_us}, double{r.compute_us}, e.true_y_m,
               e.true_ydot_m_s);
  if (r.cycle % 10 == 0)
    lateral_.push({r.t_s, double{r.y_m}, double{r.ydot_m_s}}); // 100 Hz
  if (r.flags & control::kCyclePushed) {
    segmenter_.on_push(r.t_s, double{r.push_n_s}, double{r.phase}, mode_, 0,
                       push_index_++);
    push_t.push_back(r.t_s);
    push_j.push_back(double{r.push_n_s});
  }
  if (r.flags & control::kCycleWalking) {
    if (ground_truth_)
      segmenter_.on_cycle({r.t_s, e.true_y_m, e.true_ydot_m_s, r.support_sign,
                           prev_exchanged_});
    else
      segmenter_.on_cycle({r.t_s, double{r.y_m}, double{r.ydot_m_s},
                           r.support_sign, prev_exchanged_});
  }
  prev_exchanged_ = (r.flags & control::kCycleExchanged) != 0;
  if (prev_exchanged_)
    ++steps_;
  if (r.flags & control::kCycleFell) {
    segmenter_.on_fall(r.t_s);
    segmenter_.on_reset();
    fall_t.push_back(r.t_s);
  }
  if (auto done = segmenter_.take_finished()) {
    finished_.push_back(std::move(*done));
    // Memory stays flat over hours: only the newest pushes keep their
    // trajectory and energy series (the heat map and energy figures); every
    // push keeps its step energies (the efficiency) and scalars.
    if (finished_.size() > kPushesWithTrajectories) {
      sim::PushRecord &old =
          finished_[finished_.size() - 1 - kPushesWithTrajectories];
      std::vector<sim::PhaseSample>().swap(old.trajectory);
      std::vector<double>().swap(old.excess_energy_series);
    }
  }
}

} // namespace capstep::tools
