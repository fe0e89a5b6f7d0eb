#pragma once
// What the MQTT tests need around ovicut (tests/mqtt/README.md): Debian's
// mosquitto on 127.0.0.1 on a free port, an independent subscriber (a second
// libmosquitto client, persistent session, QoS 1), the ovicut binary as a
// child process, and the two brokers that are not: a listening socket that
// never answers and a closed port.
#include <sys/types.h>

#include <chrono>
#include <functional>
#include <mutex>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

struct mosquitto;

namespace ovicut::test {

// The mosquitto binary; "" when it is not installed.
std::string mosquitto_binary();
// True when tests must fail rather than skip for a missing tool (env CI set).
bool in_ci();

int free_loopback_port();

// A fresh folder under the build's temporary space.
std::string make_temp_dir(const std::string& name);

class Broker {
 public:
  Broker(std::string dir, int port) : dir_(std::move(dir)), port_(port) {}
  ~Broker() { kill_now(); }
  // More mosquitto.conf lines (a second listener, TLS), before start().
  void set_extra_config(std::string lines) { extra_ = std::move(lines); }
  bool start();  // waits until it accepts connections (bounded, 5 s)
  void stop();   // SIGTERM (it saves its persistence), waits
  void kill_now();
  [[nodiscard]] int port() const { return port_; }

 private:
  std::string dir_;
  int port_;
  pid_t pid_ = -1;
  std::string extra_;
};

struct Message {
  std::string topic;
  std::string payload;
  bool retained = false;
  nlohmann::json json() const { return nlohmann::json::parse(payload, nullptr, false); }
};

// The supervisor: subscribes to PREFIX# with QoS 1 on every connection.
class Subscriber {
 public:
  Subscriber(int port, std::string client_id, std::string filter, bool clean_session);
  ~Subscriber();
  bool start();
  std::vector<Message> messages();
  std::vector<Message> on(const std::string& topic);
  // Waits (bounded) until pred(messages) holds.
  bool wait_for(const std::function<bool(const std::vector<Message>&)>& pred, std::chrono::milliseconds timeout);

  void on_message(const Message& m);
  void on_connect();

 private:
  int port_;
  std::string id_, filter_;
  bool clean_;
  mosquitto* mosq_ = nullptr;
  std::mutex mu_;
  std::vector<Message> msgs_;
};

// A child process: argv[0] the binary; stdout and stderr to files in dir.
class Child {
 public:
  bool start(const std::vector<std::string>& argv, const std::string& out_file);
  // Waits up to timeout; -1 if it did not end (then it is killed).
  int wait(std::chrono::milliseconds timeout);
  void kill9();
  [[nodiscard]] bool running();  // has not ended yet
  [[nodiscard]] pid_t pid() const { return pid_; }
  ~Child() { kill9(); }

 private:
  pid_t pid_ = -1;
  int status_ = -1;
};

// A socket listening on 127.0.0.1 that never accepts: the kernel completes
// the TCP handshake, nothing answers the CONNECT.
class SilentBroker {
 public:
  SilentBroker();
  ~SilentBroker();
  [[nodiscard]] int port() const { return port_; }

 private:
  int fd_ = -1;
  int port_ = 0;
};

// The shipped simulation configuration with an [mqtt] section for port.
std::string sim_config_with_mqtt(int port, const std::string& extra = "");

// Reads a whole file ("" if missing).
std::string slurp(const std::string& path);

}  // namespace ovicut::test
