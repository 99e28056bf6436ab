#pragma once
/// Live parameters of a running robot process: the controller's, the learner's (its rates and
/// bounds; not its grid) and the gait's numeric keys of the balance config, and with the actuation
/// config its compliance scales (`actuation.<path>`, control/actuation/actuation_edit.hpp), read
/// and changed over a local unix socket by `capstep param` while the loop runs.
///
/// A change is validated by the balance config's own loader: the value is put into the file's text
/// in place (control::with_balance_value) and the whole text parsed again
/// (control::parse_balance_config), so a rejected value gets the loader's message (file, line, key,
/// what is wrong, the fix) and changes nothing. An accepted one goes to the loop as a complete
/// LiveBalanceParams through a mailbox (taken at the start of a cycle) and, described, to the
/// logger (an /events message in run.mcap). `save FILE` writes the changed text back, comments
/// kept.
///
/// Protocol: one request line, one reply, then the server closes: `list`, `get NAME`,
/// `set NAME VALUE`, `save FILE` (the balance config), `save-actuation FILE`; the reply starts
/// with `ok` or `error`. The socket thread runs at
/// normal priority and never touches the loop but through the mailbox.
#include <atomic>
#include <map>
#include <mutex>
#include <string>
#include <thread>

#include "control/balance/balance_config.hpp"
#include "control/model/robot_model.hpp"
#include "rt/mailbox.hpp"
#include "rt/spsc_ring.hpp"
#include "tools/telemetry/live_params.hpp"

namespace capstep::telemetry {

class ParamServer {
 public:
  /// Reads `balance_file` (the config the run loaded) and lists its live keys. Throws naming the
  /// file when it cannot be read. `to_loop` and `to_logger` must outlive the server.
  ParamServer(std::string balance_file, rt::Mailbox<LiveBalanceParams>& to_loop,
              rt::SpscRing<ParamChange>& to_logger);
  /// Also the actuation config `actuation_file`, loaded against `model` (which must outlive the
  /// server), as it was when the loop's actuation stage was built from it.
  ParamServer(std::string balance_file, const control::RobotModel& model,
              std::string actuation_file, rt::Mailbox<LiveBalanceParams>& to_loop,
              rt::SpscRing<ParamChange>& to_logger);
  ~ParamServer();
  ParamServer(const ParamServer&) = delete;
  ParamServer& operator=(const ParamServer&) = delete;

  /// Binds `socket_path` (a stale socket there is replaced) and serves it on its own thread.
  /// Throws naming the path and the fix when it cannot (too long, folder missing, in use).
  void start(const std::string& socket_path);
  /// Stops the thread and removes the socket file. Idempotent.
  void stop();

  /// One request; returns the reply (what the socket sends back). Thread-safe.
  std::string handle(const std::string& request);
  /// The live keys and their current values. Thread-safe.
  std::map<std::string, double> values();

 private:
  void serve();
  std::string set(const std::string& name, const std::string& value);
  std::string set_actuation(const std::string& name, const std::string& value, double v);
  std::string save(const std::string& file);
  std::string save_actuation(const std::string& file);
  /// Hands an accepted change to the logger and the complete set to the loop; the reply.
  std::string accept(const std::string& name, double v);

  std::string file_;
  std::string text_;                      // the balance config as changed so far
  control::BalanceConfig balance_;        // as loaded from text_
  const control::RobotModel* model_ = nullptr;  // with the actuation config
  std::string actuation_file_, actuation_text_;
  control::ActuationConfig actuation_;
  std::map<std::string, double> values_;  // live keys and their values
  std::map<std::string, double> loaded_;  // as loaded, to count the changes
  rt::Mailbox<LiveBalanceParams>& to_loop_;
  rt::SpscRing<ParamChange>& to_logger_;
  std::mutex mutex_;  // between the socket thread and direct handle() callers; not the loop's
  std::string socket_path_;
  int listen_fd_ = -1;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

}  // namespace capstep::telemetry
