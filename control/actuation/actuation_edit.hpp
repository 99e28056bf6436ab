#pragma once
/// Live changes of config/actuation.yaml (the parameter server, tools/telemetry/param_server.hpp):
/// which numeric keys may change while the loop runs, and the edit of one value in the file's text
/// that keeps its layout and comments, so the edited text goes through the loader's validation
/// (parse_actuation_config) and can be saved back.
///
/// Live keys, named by their path in the file: the top-level numbers (gravity_scale,
/// limp_stiffness_below, goal_current_margin_nm, single_support_share) and, per servo model
/// (`servo_models.<model>.<key>`) and per joint override (`joints.<joint>.<key>`), the stiffness
/// scales stand, stance, swing and double_support. Not live: position_p_gain and
/// stall_current_a (the servo constants are computed from them at configure time), mode and
/// feed_forward (they change what the servos are sent, not how much). Configure-time code
/// (allocates, throws), not the loop.
#include <map>
#include <string>

namespace capstep::control {

/// The live keys of an actuation config text and their values. Throws on YAML syntax errors.
std::map<std::string, double> actuation_live_values(const std::string& yaml_text);

/// Whether `key` is a key of the file that is read at start only (see above).
bool actuation_start_only(const std::string& key);

/// `yaml_text` with the value of live key `key` replaced by `value` (the text written as given),
/// in a flow map (`MX-106-2.0: {stance: 1.0, ...}`) or a block line (`gravity_scale: 1.0  # ..`).
/// Throws std::runtime_error naming `name` and the key when the key has no single place.
std::string with_actuation_value(const std::string& yaml_text, const std::string& key,
                                 const std::string& value, const std::string& name);

}  // namespace capstep::control
