// `capstep param`: read and change the live parameters of a running `capstep run` over its unix
// socket (tools/telemetry/param_server.hpp): list, get NAME, set NAME VALUE, save FILE,
// save-actuation FILE.
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <memory>
#include <string>

#include "tools/command_registry.hpp"

namespace {

using namespace capstep;

struct ParamArgs {
  std::string socket = "run-results/param.sock";
  std::string name, value;
};

/// Sends one request line and prints the reply; a reply starting with "error" exits 1.
void request(const ParamArgs& a, const std::string& line) {
  sockaddr_un addr{};
  addr.sun_family = AF_UNIX;
  if (a.socket.size() >= sizeof addr.sun_path) {
    std::fprintf(stderr, "capstep param: --socket %s is too long\n", a.socket.c_str());
    throw tools::ExitCode{2};
  }
  std::memcpy(addr.sun_path, a.socket.c_str(), a.socket.size() + 1);
  const int fd = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (fd < 0 || ::connect(fd, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) != 0) {
    std::fprintf(stderr,
                 "capstep param: cannot connect to %s (%s); is `capstep run` running with that "
                 "--out (or --param-socket)? Point --socket at its param.sock\n",
                 a.socket.c_str(), std::strerror(errno));
    if (fd >= 0) ::close(fd);
    throw tools::ExitCode{1};
  }
  const std::string msg = line + "\n";
  if (::write(fd, msg.data(), msg.size()) != static_cast<ssize_t>(msg.size())) {
    ::close(fd);
    throw std::runtime_error("capstep param: the request could not be sent");
  }
  std::string reply;
  char buf[1024];
  for (ssize_t n; (n = ::read(fd, buf, sizeof buf)) > 0;)
    reply.append(buf, static_cast<std::size_t>(n));
  ::close(fd);
  std::fputs(reply.c_str(), reply.rfind("error", 0) == 0 ? stderr : stdout);
  if (reply.rfind("ok", 0) != 0) throw tools::ExitCode{1};
}

const tools::CommandRegistration kParam{[](CLI::App& app) {
  auto* param =
      app.add_subcommand("param",
                         "Read and change the controller, learner and gait parameters of a running "
                         "`capstep run` (docs/telemetry.md)");
  param->require_subcommand(1);
  param->fallthrough();  // --socket before or after the verb
  auto a = std::make_shared<ParamArgs>();
  param->add_option("--socket", a->socket, "The run's parameter socket")->capture_default_str();
  auto* list = param->add_subcommand("list", "Every live parameter and its value");
  list->callback([a] { request(*a, "list"); });
  auto* get = param->add_subcommand("get", "One parameter's value");
  get->add_option("name", a->name, "section.key, e.g. controller.alpha")->required();
  get->callback([a] { request(*a, "get " + a->name); });
  auto* set = param->add_subcommand(
      "set",
      "Change a parameter; checked with the config loader's rules, used from the loop's "
      "next cycle, logged as an /events message");
  set->add_option("name", a->name, "section.key, e.g. gait.step_height")->required();
  set->add_option("value", a->value, "The new value")->required();
  set->callback([a] { request(*a, "set " + a->name + " " + a->value); });
  auto* save = param->add_subcommand("save", "Write the balance config with the changes");
  save->add_option("file", a->name, "The YAML file to write")->required();
  save->callback([a] { request(*a, "save " + a->name); });
  auto* save_actuation = param->add_subcommand(
      "save-actuation", "Write the actuation config with the changes of its compliance scales");
  save_actuation->add_option("file", a->name, "The YAML file to write")->required();
  save_actuation->callback([a] { request(*a, "save-actuation " + a->name); });
}};

}  // namespace
