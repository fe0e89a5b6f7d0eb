#include "broker_rig.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <mosquitto.h>
#include <netinet/in.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "config/loader.hpp"

namespace ovicut::test {
namespace {
bool can_connect(int port) {
  const int fd = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<std::uint16_t>(port));
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  const bool ok = ::connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0;
  ::close(fd);
  return ok;
}
}  // namespace

std::string mosquitto_binary() {
  for (const char* p : {"/usr/sbin/mosquitto", "/usr/bin/mosquitto"})
    if (::access(p, X_OK) == 0) return p;
  return "";
}

bool in_ci() { return std::getenv("CI") != nullptr; }

int free_loopback_port() {
  const int fd = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a);
  socklen_t n = sizeof a;
  ::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &n);
  ::close(fd);
  return ntohs(a.sin_port);
}

std::string make_temp_dir(const std::string& name) {
  const auto base = std::filesystem::temp_directory_path() / ("ovicut-mqtt-" + std::to_string(::getpid()));
  const auto d = base / name;
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d.string();
}

bool Broker::start() {
  const std::string conf = dir_ + "/mosquitto.conf";
  std::ofstream(conf) << "listener " << port_ << " 127.0.0.1\n"
                      << "allow_anonymous true\n"
                      << "persistence true\n"
                      << "persistence_location " << dir_ << "/\n"
                      << "user root\n"  // no effect unless run as root (a CI container): keep the folder writable
                      << "log_dest file " << dir_ << "/mosquitto.log\n"
                      << extra_;
  const std::string bin = mosquitto_binary();
  pid_ = ::fork();
  if (pid_ == 0) {
    const int fd = ::open((dir_ + "/mosquitto.out").c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
    ::dup2(fd, 1);
    ::dup2(fd, 2);
    ::execl(bin.c_str(), bin.c_str(), "-c", conf.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  for (int i = 0; i < 250; ++i) {
    if (can_connect(port_)) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return false;
}

void Broker::stop() {
  if (pid_ <= 0) return;
  ::kill(pid_, SIGTERM);
  ::waitpid(pid_, nullptr, 0);
  pid_ = -1;
}

void Broker::kill_now() {
  if (pid_ <= 0) return;
  ::kill(pid_, SIGKILL);
  ::waitpid(pid_, nullptr, 0);
  pid_ = -1;
}

Subscriber::Subscriber(int port, std::string client_id, std::string filter, bool clean_session)
    : port_(port), id_(std::move(client_id)), filter_(std::move(filter)), clean_(clean_session) {}

Subscriber::~Subscriber() {
  if (mosq_ == nullptr) return;
  mosquitto_disconnect(mosq_);
  mosquitto_loop_stop(mosq_, true);
  mosquitto_destroy(mosq_);
}

bool Subscriber::start() {
  mosquitto_lib_init();
  mosq_ = mosquitto_new(id_.c_str(), clean_, this);
  if (mosq_ == nullptr) return false;
  mosquitto_reconnect_delay_set(mosq_, 1, 1, false);
  mosquitto_connect_callback_set(mosq_, [](mosquitto*, void* o, int rc) {
    if (rc == 0) static_cast<Subscriber*>(o)->on_connect();
  });
  mosquitto_message_callback_set(mosq_, [](mosquitto*, void* o, const mosquitto_message* m) {
    Message msg;
    msg.topic = m->topic;
    msg.payload.assign(static_cast<const char*>(m->payload), static_cast<std::size_t>(m->payloadlen));
    msg.retained = m->retain;
    static_cast<Subscriber*>(o)->on_message(msg);
  });
  if (mosquitto_connect(mosq_, "127.0.0.1", port_, 10) != MOSQ_ERR_SUCCESS) return false;
  if (mosquitto_loop_start(mosq_) != MOSQ_ERR_SUCCESS) return false;
  return wait_for([](const std::vector<Message>&) { return true; }, std::chrono::milliseconds(10));
}

void Subscriber::on_connect() { mosquitto_subscribe(mosq_, nullptr, filter_.c_str(), 1); }

void Subscriber::on_message(const Message& m) {
  std::lock_guard<std::mutex> lk(mu_);
  msgs_.push_back(m);
}

std::vector<Message> Subscriber::messages() {
  std::lock_guard<std::mutex> lk(mu_);
  return msgs_;
}

std::vector<Message> Subscriber::on(const std::string& topic) {
  std::vector<Message> out;
  for (auto& m : messages())
    if (m.topic == topic) out.push_back(m);
  return out;
}

bool Subscriber::wait_for(const std::function<bool(const std::vector<Message>&)>& pred,
                          std::chrono::milliseconds timeout) {
  const auto until = std::chrono::steady_clock::now() + timeout;
  for (;;) {
    if (pred(messages())) return true;
    if (std::chrono::steady_clock::now() >= until) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
}

bool Child::start(const std::vector<std::string>& argv, const std::string& out_file) {
  pid_ = ::fork();
  if (pid_ == 0) {
    const int fd = ::open(out_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    ::dup2(fd, 1);
    ::dup2(fd, 2);
    std::vector<char*> a;
    for (const auto& s : argv) a.push_back(const_cast<char*>(s.c_str()));
    a.push_back(nullptr);
    ::execv(a[0], a.data());
    ::_exit(127);
  }
  return pid_ > 0;
}

bool Child::running() {
  if (pid_ <= 0) return false;
  int st = 0;
  if (::waitpid(pid_, &st, WNOHANG) != pid_) return true;
  pid_ = -1;
  status_ = WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
  return false;
}

int Child::wait(std::chrono::milliseconds timeout) {
  if (pid_ <= 0) return status_;
  const auto until = std::chrono::steady_clock::now() + timeout;
  for (;;) {
    int st = 0;
    if (::waitpid(pid_, &st, WNOHANG) == pid_) {
      pid_ = -1;
      return WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
    }
    if (std::chrono::steady_clock::now() >= until) {
      kill9();
      return -1;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
}

void Child::kill9() {
  if (pid_ <= 0) return;
  ::kill(pid_, SIGKILL);
  ::waitpid(pid_, nullptr, 0);
  pid_ = -1;
}

SilentBroker::SilentBroker() {
  fd_ = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ::bind(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a);
  ::listen(fd_, 16);
  socklen_t n = sizeof a;
  ::getsockname(fd_, reinterpret_cast<sockaddr*>(&a), &n);
  port_ = ntohs(a.sin_port);
}

SilentBroker::~SilentBroker() {
  if (fd_ >= 0) ::close(fd_);
}

std::string sim_config_with_mqtt(int port, const std::string& extra) {
  std::ostringstream s;
  s << config::embedded_sim_toml() << "\n[mqtt]\nbroker = \"127.0.0.1:" << port << "\"\n"
    << "site = \"plant1\"\narea = \"lamb\"\nline = \"line2\"\ncell = \"cell3\"\nkeepalive_s = 5\n"
    << extra;
  return s.str();
}

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace ovicut::test
