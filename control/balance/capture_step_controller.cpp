#include "control/balance/capture_step_controller.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace capstep::control {

const char* to_string(BalanceMode mode) noexcept {
  switch (mode) {
    case BalanceMode::open_loop:
      return "open_loop";
    case BalanceMode::timing:
      return "timing";
    case BalanceMode::timing_step:
      return "timing_step";
    case BalanceMode::timing_step_learning:
      return "timing_step_learning";
  }
  return "?";
}

bool parse_balance_mode(const std::string& name, BalanceMode& mode) noexcept {
  for (const BalanceMode m : {BalanceMode::open_loop, BalanceMode::timing, BalanceMode::timing_step,
                              BalanceMode::timing_step_learning}) {
    if (name == to_string(m)) {
      mode = m;
      return true;
    }
  }
  return false;
}

const char* to_string(CaptureStepCase c) noexcept {
  switch (c) {
    case CaptureStepCase::nominal:
      return "nominal";
    case CaptureStepCase::overdue:
      return "overdue";
    case CaptureStepCase::stalling:
      return "stalling";
    case CaptureStepCase::crossing:
      return "crossing";
    case CaptureStepCase::invalid:
      return "invalid";
    case CaptureStepCase::open_loop:
      return "open_loop";
  }
  return "?";
}

std::string validate(const CaptureStepParams& p) {
  std::ostringstream err;
  // Upper bounds a humanoid cannot exceed: beyond them the LIP's cosh and sinh overflow into
  // NaN step sizes (omega = 1e308) long before anything fails.
  auto positive = [&](const char* name, double v, double max, const char* unit) {
    if (!(v > 0.0) || !(v <= max))
      err << name << " = " << v << " must be in (0, " << max << "] " << unit << "; ";
  };
  positive("omega", p.omega, 20.0, "1/s");
  positive("alpha", p.alpha, 1.0, "m");
  positive("delta", p.delta, 1.0, "m");
  positive("open_loop_step_time", p.open_loop_step_time, 10.0, "s");
  positive("nominal_step_size", p.nominal_step_size, 2.0, "m");
  positive("crossing_wait_time", p.crossing_wait_time, 10.0, "s");
  positive("max_step_time", p.max_step_time, 10.0, "s");
  positive("min_step_size", p.min_step_size, 2.0, "m");
  positive("max_step_size", p.max_step_size, 2.0, "m");
  if (!(p.zmp_limit >= 0.0) || !(p.zmp_limit < p.alpha)) {
    err << "zmp_limit = " << p.zmp_limit << " must be in [0, alpha = " << p.alpha
        << ") (0: point foot; the pivot must stay between the foot and the apex); ";
  }
  if (!(p.delta > p.alpha)) {
    err << "delta = " << p.delta << " must exceed alpha = " << p.alpha
        << " (the CoM reaches the exchange location after the apex; rerun `capstep identify`); ";
  }
  if (!(p.min_step_size < p.max_step_size)) {
    err << "min_step_size must be < max_step_size; ";
  }
  if (p.nominal_step_size < p.min_step_size || p.nominal_step_size > p.max_step_size) {
    err << "nominal_step_size must lie in [min_step_size, max_step_size]; ";
  }
  if (!(std::abs(p.identified_pivot) <= 0.5)) {
    err << "identified_pivot = " << p.identified_pivot
        << " must be in [-0.5, 0.5] m (rerun `capstep identify`); ";
  } else if (p.identified_pivot != 0.0) {
    const std::string about = validate(about_pivot(p));
    if (!about.empty())
      err << "about the identified pivot (" << p.identified_pivot << " m from the sole): " << about;
  }
  return err.str();
}

double nominal_half_step_time(const CaptureStepParams& p) noexcept {
  const double c = p.identified_pivot;
  return std::acosh((p.delta - c) / (p.alpha - c)) / p.omega;
}

CaptureStepParams about_pivot(const CaptureStepParams& p) noexcept {
  CaptureStepParams q = p;
  const double c = p.identified_pivot;
  q.alpha -= c;
  q.delta -= c;
  // The next pivot lies at S - c from the sole (mirrored into the new support), this one at c.
  q.nominal_step_size -= 2.0 * c;
  q.min_step_size -= 2.0 * c;
  q.max_step_size -= 2.0 * c;
  q.identified_pivot = 0.0;
  return q;
}

namespace {
StepCommand capture_step_about_sole(const CaptureStepParams& p, BalanceMode mode,
                                    const CaptureStepInput& in) noexcept;
}  // namespace

StepCommand compute_capture_step(const CaptureStepParams& p, BalanceMode mode,
                                 const CaptureStepInput& in) noexcept {
  const double c = p.identified_pivot;
  if (c == 0.0) return capture_step_about_sole(p, mode, in);
  // The pendulum pivots at c (mirrored) from the sole: solve about the pivots and map the
  // positions back to the soles.
  const double l = in.support_sign >= 0 ? 1.0 : -1.0;
  CaptureStepInput about = in;
  about.y -= l * c;
  StepCommand out = capture_step_about_sole(about_pivot(p), mode, about);
  out.step_size += l * 2.0 * c;
  out.F += l * c;
  out.at_exchange.y += l * c;
  out.zmp += l * c;
  out.F_model += c;
  return out;
}

namespace {
StepCommand capture_step_about_sole(const CaptureStepParams& p, BalanceMode mode,
                                    const CaptureStepInput& in) noexcept {
  const double l = in.support_sign >= 0 ? 1.0 : -1.0;
  const LipState m{l * in.y, l * in.ydot};  // mirrored to right support
  StepCommand out;

  // Bounded ZMP offset (mirrored frame), 0 for the point foot.
  double z = 0.0;
  const bool finite = std::isfinite(m.y) && std::isfinite(m.ydot);
  if (p.zmp_limit > 0.0 && mode != BalanceMode::open_loop && finite) {
    // Over the last kZmpMinHorizon of the nominal time the offset fades to the point foot's 0:
    // solved over an ever shorter horizon it would flip between the bounds from cycle to cycle.
    const double left = 2.0 * nominal_half_step_time(p) - in.time_in_step;
    const double z_free = lip_zmp_to_reach(m, p.omega, p.delta, std::max(left, kZmpMinHorizon));
    const double fade = std::clamp(left / kZmpMinHorizon, 0.0, 1.0);
    z = std::isfinite(z_free) && std::isfinite(fade)
            ? fade * std::clamp(z_free, -p.zmp_limit, p.zmp_limit)
            : 0.0;
  }
  const LipState mz{m.y - z, m.ydot};  // about the ZMP
  const double delta_z = p.delta - z;

  // Step timing T (mirrored frame).
  double t_step = 0.0;
  CaptureStepCase status = CaptureStepCase::nominal;
  const double energy = lip_orbital_energy(mz, p.omega);
  if (!finite) {
    status = CaptureStepCase::invalid;
    t_step = p.crossing_wait_time;
  } else if (mode == BalanceMode::open_loop) {
    status = CaptureStepCase::open_loop;
    t_step = p.open_loop_step_time - in.time_in_step;
  } else if (m.y <= 0.0 || (energy > 0.0 && m.ydot < 0.0)) {
    status = CaptureStepCase::crossing;
    t_step = p.crossing_wait_time;
  } else if (m.y >= p.delta && m.ydot >= 0.0) {
    status = CaptureStepCase::overdue;
    t_step = 0.0;
  } else if (energy < lip_energy_of_apex(delta_z, p.omega)) {
    status = CaptureStepCase::stalling;  // turns back outside delta: step at the apex
    t_step = lip_time_to_apex(mz, p.omega);
  } else {
    t_step = lip_time_to_location(mz, p.omega, delta_z);
  }
  if (!std::isfinite(t_step)) t_step = 0.0;  // cannot happen for the branches above; defensive
  t_step = std::clamp(t_step, 0.0, p.max_step_time);

  // Step size in the mirrored frame: S_m = y' + F_m - f.
  LipState ex = lip_propagate(mz, p.omega, t_step);
  ex.y += z;
  const double f_model = std::sqrt(ex.ydot * ex.ydot / (p.omega * p.omega) + p.alpha * p.alpha);
  double s_m = p.nominal_step_size;
  const bool use_model_step =
      (mode == BalanceMode::timing_step || mode == BalanceMode::timing_step_learning) &&
      (status == CaptureStepCase::nominal || status == CaptureStepCase::overdue ||
       status == CaptureStepCase::stalling);
  if (use_model_step) {
    s_m = ex.y + f_model;
    if (mode == BalanceMode::timing_step_learning && std::isfinite(in.learned_correction)) {
      s_m -= in.learned_correction;
    }
  }
  const double s_clamped = std::clamp(s_m, p.min_step_size, p.max_step_size);
  out.clamped = s_clamped != s_m;

  out.T = t_step;
  out.F = l * (s_clamped - ex.y);
  out.step_size = l * s_clamped;
  out.F_model = f_model;
  out.at_exchange = {l * ex.y, l * ex.ydot};
  out.zmp = l * z;
  out.status = status;
  return out;
}
}  // namespace

}  // namespace capstep::control
