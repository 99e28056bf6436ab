#include "tools/telemetry/param_server.hpp"

#include <poll.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>

#include "control/actuation/actuation_edit.hpp"
#include "control/balance/balance_config.hpp"

namespace capstep::telemetry {
namespace {

/// The sections whose numeric keys are live. The learner's grid sizes its table at start.
constexpr const char* kLiveSections[] = {"controller", "learner", "gait"};
const std::set<std::string> kStartOnly = {"learner.y_min",    "learner.y_max",
                                          "learner.y_nodes",  "learner.ydot_min",
                                          "learner.ydot_max", "learner.ydot_nodes"};

std::string number_text(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

/// The live keys of a balance config text and their values.
std::map<std::string, double> live_values(const std::string& text) {
  const YAML::Node root = YAML::Load(text);
  std::map<std::string, double> out;
  for (const char* section : kLiveSections) {
    for (const auto& kv : root[section]) {
      const std::string name = std::string(section) + "." + kv.first.as<std::string>();
      double v = 0.0;
      if (kStartOnly.count(name) == 0 && YAML::convert<double>::decode(kv.second, v)) out[name] = v;
    }
  }
  return out;
}

/// Live actuation keys are the actuation config's paths behind this prefix.
constexpr std::string_view kActuation = "actuation.";

std::string read_text(const std::string& file, const char* what) {
  std::ifstream in(file);
  if (!in) throw std::runtime_error(file + ": cannot read " + what + " for live parameters");
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// The loader's message when `load` throws, or "" when it loads.
template <typename Load>
std::string load_error(Load load) {
  try {
    load();
    return "";
  } catch (const std::runtime_error& e) {
    return e.what();
  }
}

/// The reply to a value the loader refused (its message: file, line, key, rule).
std::string refusal(const std::string& name, const std::string& value, std::string err) {
  while (!err.empty() && (err.back() == ' ' || err.back() == ';')) err.pop_back();
  return "error: " + name + " = " + value + " rejected by the config's rules: " + err +
         "; nothing changed\n";
}

}  // namespace

ParamServer::ParamServer(std::string balance_file, rt::Mailbox<LiveBalanceParams>& to_loop,
                         rt::SpscRing<ParamChange>& to_logger)
    : file_(std::move(balance_file)), to_loop_(to_loop), to_logger_(to_logger) {
  text_ = read_text(file_, "the balance config");
  balance_ = control::parse_balance_config(text_, file_);
  values_ = live_values(text_);
  loaded_ = values_;
}

ParamServer::ParamServer(std::string balance_file, const control::RobotModel& model,
                         std::string actuation_file, rt::Mailbox<LiveBalanceParams>& to_loop,
                         rt::SpscRing<ParamChange>& to_logger)
    : ParamServer(std::move(balance_file), to_loop, to_logger) {
  model_ = &model;
  actuation_file_ = std::move(actuation_file);
  actuation_text_ = read_text(actuation_file_, "the actuation config");
  actuation_ = control::parse_actuation_config(actuation_text_, actuation_file_, model);
  for (const auto& [k, v] : control::actuation_live_values(actuation_text_))
    values_[std::string(kActuation) + k] = v;
  loaded_ = values_;
}

ParamServer::~ParamServer() { stop(); }

void ParamServer::start(const std::string& socket_path) {
  sockaddr_un addr{};
  addr.sun_family = AF_UNIX;
  if (socket_path.empty() || socket_path.size() >= sizeof addr.sun_path)
    throw std::runtime_error("the parameter socket " + socket_path + ": needs 1 to " +
                             std::to_string(sizeof addr.sun_path - 1) +
                             " bytes; choose a shorter --param-socket");
  std::memcpy(addr.sun_path, socket_path.c_str(), socket_path.size() + 1);
  struct stat st {};
  if (::lstat(socket_path.c_str(), &st) == 0 && S_ISSOCK(st.st_mode)) {
    const int probe = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
    const bool in_use =
        probe >= 0 && ::connect(probe, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) == 0;
    if (probe >= 0) ::close(probe);
    if (in_use)
      throw std::runtime_error("the parameter socket " + socket_path +
                               " is in use by another run; choose another --param-socket");
    ::unlink(socket_path.c_str());  // left by a run that did not end cleanly
  }
  listen_fd_ = ::socket(AF_UNIX, SOCK_STREAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (listen_fd_ < 0 ||
      ::bind(listen_fd_, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) != 0 ||
      ::listen(listen_fd_, 4) != 0) {
    const std::string why = std::strerror(errno);
    if (listen_fd_ >= 0) ::close(listen_fd_);
    listen_fd_ = -1;
    throw std::runtime_error("the parameter socket " + socket_path + ": cannot listen (" + why +
                             "); check its folder exists or choose another --param-socket");
  }
  socket_path_ = socket_path;
  stop_.store(false);
  thread_ = std::thread([this] { serve(); });
}

void ParamServer::stop() {
  stop_.store(true);
  if (thread_.joinable()) thread_.join();
  if (listen_fd_ >= 0) {
    ::close(listen_fd_);
    listen_fd_ = -1;
    ::unlink(socket_path_.c_str());
  }
}

void ParamServer::serve() {
  while (!stop_.load()) {
    pollfd p{listen_fd_, POLLIN, 0};
    if (::poll(&p, 1, 100) <= 0) continue;  // wakes every 100 ms to see stop()
    const int fd = ::accept4(listen_fd_, nullptr, nullptr, SOCK_CLOEXEC);
    if (fd < 0) continue;
    // A client that sends nothing is dropped after 1 s: it must not hold the server.
    timeval tv{1, 0};
    ::setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
    ::setsockopt(fd, SOL_SOCKET, SO_SNDTIMEO, &tv, sizeof tv);
    std::string line;
    char buf[512];
    while (line.find('\n') == std::string::npos && line.size() < 4096) {
      const ssize_t n = ::read(fd, buf, sizeof buf);
      if (n <= 0) break;
      line.append(buf, static_cast<std::size_t>(n));
    }
    const std::string reply = handle(line.substr(0, line.find('\n')));
    std::size_t sent = 0;
    while (sent < reply.size()) {
      const ssize_t n = ::write(fd, reply.data() + sent, reply.size() - sent);
      if (n <= 0) break;
      sent += static_cast<std::size_t>(n);
    }
    ::close(fd);
  }
}

std::string ParamServer::handle(const std::string& request) {
  std::lock_guard<std::mutex> lock(mutex_);
  std::istringstream in(request);
  std::string verb, name, value, extra;
  in >> verb >> name >> value >> extra;
  if (verb == "list" && name.empty()) {
    std::string out =
        "ok " + std::to_string(values_.size()) + " live parameters of " + file_ +
        (actuation_file_.empty() ? "" : " and " + actuation_file_) + "\n";
    for (const auto& [k, v] : values_) out += k + " " + number_text(v) + "\n";
    return out;
  }
  if (verb == "get" && !name.empty() && value.empty()) {
    const auto it = values_.find(name);
    if (it == values_.end())
      return "error: " + name + ": no such live parameter (`capstep param list` names them)\n";
    return "ok " + name + " " + number_text(it->second) + "\n";
  }
  if (verb == "set" && !value.empty() && extra.empty()) return set(name, value);
  if (verb == "save" && !name.empty() && value.empty()) return save(name);
  if (verb == "save-actuation" && !name.empty() && value.empty()) return save_actuation(name);
  return "error: '" + request +
         "': use list, get NAME, set NAME VALUE, save FILE or save-actuation FILE\n";
}

std::map<std::string, double> ParamServer::values() {
  std::lock_guard<std::mutex> lock(mutex_);
  return values_;
}

std::string ParamServer::set(const std::string& name, const std::string& value) {
  const auto it = values_.find(name);
  if (it == values_.end()) {
    if (kStartOnly.count(name) != 0)
      return "error: " + name + " sizes the learner's table and is read at start only; edit " +
             file_ + " and restart\n";
    if (name.rfind(kActuation, 0) == 0 && control::actuation_start_only(name))
      return "error: " + name + " is read at start only (the servo constants and what the "
             "servos are sent); edit " + actuation_file_ + " and restart\n";
    return "error: " + name + ": no such live parameter (`capstep param list` names them)\n";
  }
  char* end = nullptr;
  const double v = std::strtod(value.c_str(), &end);
  if (end == value.c_str() || *end != '\0' || !std::isfinite(v))
    return "error: " + name + ": '" + value + "' is not a finite number; nothing changed\n";
  if (name.rfind(kActuation, 0) == 0) return set_actuation(name, value, v);
  const std::size_t dot = name.find('.');
  std::string text;
  try {
    text =
        control::with_balance_value(text_, name.substr(0, dot), name.substr(dot + 1), value, file_);
  } catch (const std::runtime_error& e) {
    return std::string("error: ") + e.what() + "\n";
  }
  control::BalanceConfig config;
  std::string err = load_error([&] { config = control::parse_balance_config(text, file_); });
  if (!err.empty()) return refusal(name, value, err);
  text_ = std::move(text);
  balance_ = config;
  return accept(name, v);
}

std::string ParamServer::set_actuation(const std::string& name, const std::string& value,
                                       double v) {
  const std::string key = name.substr(kActuation.size());
  std::string text;
  try {
    text = control::with_actuation_value(actuation_text_, key, value, actuation_file_);
  } catch (const std::runtime_error& e) {
    return std::string("error: ") + e.what() + "\n";
  }
  control::ActuationConfig config;
  std::string err = load_error(
      [&] { config = control::parse_actuation_config(text, actuation_file_, *model_); });
  if (!err.empty()) return refusal(name, value, err);
  actuation_text_ = std::move(text);
  actuation_ = config;
  return accept(name, v);
}

std::string ParamServer::accept(const std::string& name, double v) {
  double& current = values_.at(name);
  ParamChange change;
  std::snprintf(change.name.data(), change.name.size(), "%s", name.c_str());
  change.old_value = current;
  change.new_value = v;
  to_logger_.try_push(change);  // first: the logger finds it once the loop flags the cycle
  LiveBalanceParams p{balance_.controller, balance_.learner, balance_.gait, model_ != nullptr,
                      actuation_};
  to_loop_.write(p);
  current = v;
  return "ok " + name + " = " + number_text(v) + " (was " + number_text(change.old_value) +
         "); the loop uses it from its next cycle\n";
}

std::string ParamServer::save_actuation(const std::string& file) {
  if (model_ == nullptr) return "error: this run has no live actuation parameters\n";
  std::ofstream out(file, std::ios::trunc);
  out << actuation_text_;
  out.flush();
  if (!out) return "error: " + file + ": cannot write the actuation config\n";
  return "ok saved " + file + " (the actuation config with this run's changes)\n";
}

std::string ParamServer::save(const std::string& file) {
  try {
    control::write_balance_text(file, text_);
  } catch (const std::runtime_error& e) {
    return std::string("error: ") + e.what() + "\n";
  }
  int changed = 0;
  for (const auto& [k, v] : values_)
    if (loaded_.at(k) != v) ++changed;
  return "ok saved " + file + " (" + std::to_string(changed) + " value(s) changed from " + file_ +
         ")\n";
}

}  // namespace capstep::telemetry
