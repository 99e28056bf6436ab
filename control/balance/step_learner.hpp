#pragma once
/// Online learner of the capture-step foot-placement error (Missura et al., RoboCup 2013,
/// "Experimental Setup"; capture-steps notes sections 1.2 and 7).
///
/// f is a regular 2-D grid over the mirrored lateral CoM state (ym, ydm) = l (y, ydot) with
/// bilinear interpolation, f = 0 at start. The controller's step becomes F - f(ym, ydm).
/// Update (paper): at the end of a step, every state (ym, ydm)_i visited during that step gets
///   f_i += eta (y_apex - alpha),
/// where y_apex is the measured apex distance. Choices made here (docs/capture_steps.md):
///  - Which apex: the foot placed at the end of step k sets the apex of step k+1, so the states of
///    step k are updated with the apex of step k+1, applied when step k+1 ends. The apex distance
///    is the minimum of ym over step k+1 (the paper's "minimal distance between the pivot and the
///    CoM"); a minimum of sampled positions is robust to the velocity noise a sign-change test
///    suffers from. A step in which the CoM reached ym <= 0 (crossed the support foot) has no apex:
///    the waiting update is dropped; so is everything pending at reset_step().
///  - update_mode per_cell (default): every grid vertex of every cell visited during the step gets
///    eta e once. Bilinear weights sum to 1 in a cell, so f rises by exactly eta e at every visited
///    state, as the paper's rule says, however many cycles the CoM spent in the cell.
///    per_sample: each cycle's sample spreads eta e over its 4 vertices by its bilinear weights
///    (the effective rate then grows with the number of cycles spent in a cell).
///  - The error is clipped to +-max_error, f to +-max_correction.
/// Memory is sized in the constructor; record/correction/support_exchanged/reset_step are noexcept
/// and allocation-free (the visited-vertex buffers hold every vertex, so they cannot overflow).
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace capstep::control {

enum class LearnerUpdateMode : std::uint8_t { per_cell, per_sample };

/// Grid and learning parameters (config/balance.yaml, section `learner`).
struct StepLearnerParams {
  double y_min = -0.05;  ///< [m] mirrored CoM position range (support foot at 0, swing side > 0)
  double y_max = 0.25;
  int y_nodes = 31;        ///< 1 cm spacing
  double ydot_min = -1.0;  ///< [m/s] covers the nominal exchange speed plus a 9 N*s push on 13.5 kg
  double ydot_max = 1.0;
  int ydot_nodes = 41;           ///< 0.05 m/s spacing
  double eta = 0.2;              ///< learning rate (paper)
  double max_correction = 0.05;  ///< [m] bound on |f|
  double max_error = 0.05;       ///< [m] bound on |y_apex - alpha| used in one update
  LearnerUpdateMode update_mode = LearnerUpdateMode::per_cell;
  /// [J/kg] a change of the measured orbital energy larger than this within 40 ms of one step is
  /// taken as an external disturbance (a push): see StepLearner::disturbed(). 0 disables.
  double disturbance_energy = 0.0;
  /// Gait phase in [0, 1) from which a step's states are remembered for its update (the apex is
  /// tracked over the whole step). 0: every state of the step, the paper's rule. Later: only the
  /// states whose commands the swing foot lands on (docs/capture_steps.md, "Learner").
  double record_from_phase = 0.0;
};

/// Empty if usable, else a message naming the field and the fix.
std::string validate(const StepLearnerParams& p);

struct StepLearnerStats {
  std::uint64_t updates = 0;          ///< steps whose states were updated
  std::uint64_t skipped_no_apex = 0;  ///< steps dropped because the next step showed no apex
  std::uint64_t out_of_range = 0;     ///< samples outside the grid (not recorded)
  std::uint64_t disturbances = 0;     ///< disturbed() calls
  double last_apex = 0.0;             ///< [m] last measured apex distance (mirrored)
  double last_error = 0.0;            ///< [m] last y_apex - alpha
};

class StepLearner {
 public:
  /// Allocates the table and the visited buffers. alpha: the controller's nominal apex [m].
  /// Throws std::invalid_argument if validate(params) fails.
  StepLearner(const StepLearnerParams& params, double alpha);

  /// f(ym, ydm) [m], bilinear, the state clamped to the grid. Mirrored state.
  double correction(double ym, double ydm) const noexcept;

  /// Per cycle: remember the visited state of the current step and track its apex (min ym).
  /// Mirrored state.
  /// remember = false: track the apex only (the caller's record_from_phase says which states).
  void record(double ym, double ydm, bool remember = true) noexcept;

  /// End of the current step (support exchange): the previous step's states are updated with
  /// this step's apex (or dropped if it had none); this step's states then await the next apex.
  void support_exchanged() noexcept;

  /// An external disturbance hit during the current step: the states visited so far did not lead
  /// to the apex that follows, and the apex this step shows is the push's, not the last foot
  /// placement's. Both the current step's states and the update waiting for this step's apex are
  /// dropped; states recorded after the call are learned as usual (the capture step's own error).
  void disturbed() noexcept;

  /// Discard everything pending (fall, reset to standing): never learn across a reset. f is kept.
  void reset_step() noexcept;

  /// Zero the table and the statistics.
  void clear() noexcept;

  const StepLearnerParams& params() const noexcept { return params_; }
  /// Replaces the rates and bounds (eta, max_correction, max_error, disturbance_energy,
  /// record_from_phase) and alpha, keeping the table. Precondition: the grid (y_*, ydot_*) is the
  /// one the table was sized for, and validate(params) is empty. Loop function.
  void set_params(const StepLearnerParams& params, double alpha) noexcept {
    params_ = params;
    alpha_ = alpha;
  }
  double alpha() const noexcept { return alpha_; }
  const StepLearnerStats& stats() const noexcept { return stats_; }
  /// Node values, index iy * ydot_nodes + id.
  const std::vector<double>& values() const noexcept { return f_; }
  std::size_t node_count() const noexcept { return f_.size(); }
  double node_y(int iy) const noexcept { return params_.y_min + iy * dy_; }
  double node_ydot(int id) const noexcept { return params_.ydot_min + id * dyd_; }

  /// Writes the table atomically (temp file in the same folder, fsync, rename): a crash leaves the
  /// old file or the new one, never half of one. Throws std::runtime_error naming the path.
  void save(const std::string& path) const;
  /// Reads a table written by save. The file must match this learner's grid and alpha; nothing is
  /// changed unless the whole file is valid. Throws std::runtime_error "path:line: what; fix".
  void load(const std::string& path);

 private:
  struct Visited {
    std::vector<double> weight;       // per vertex, pending update weight
    std::vector<std::uint8_t> mark;   // per vertex, already listed
    std::vector<std::uint32_t> list;  // listed vertices, first `count` valid
    std::size_t count = 0;
  };
  void touch(Visited& v, std::uint32_t vertex, double w) noexcept;
  void apply(Visited& v, double error) noexcept;
  static void drop(Visited& v) noexcept;

  StepLearnerParams params_;
  double alpha_;
  double dy_, dyd_;
  std::vector<double> f_;
  Visited visited_[2];
  int current_ = 0;  // visited_[current_]: this step; the other: the previous step awaiting apex
  bool awaiting_ = false;
  bool have_sample_ = false;  // this step recorded a finite state
  bool crossed_ = false;      // this step reached ym <= 0
  double min_y_ = 0.0;        // this step's apex so far
  StepLearnerStats stats_;
};

}  // namespace capstep::control
