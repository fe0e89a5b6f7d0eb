#include "sim/valve_terminal/valve_terminal_server.hpp"

#include <arpa/inet.h>
#include <modbus/modbus.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <stdexcept>

namespace ovicut::sim {

ValveTerminalServer::ValveTerminalServer(const config::ModbusMap& map, const VtServerOptions& opt,
                                         const VtModelParams& params)
    : opt_(opt), model_(map, clock_.now(), params) {
  ctx_ = modbus_new_tcp("127.0.0.1", 1502);  // never connected or bound: only modbus_set_socket
  if (ctx_ == nullptr) throw std::runtime_error("valve terminal simulator: modbus_new_tcp failed");
  modbus_set_byte_timeout(ctx_, 0, 100'000);
  modbus_set_indication_timeout(ctx_, 0, 100'000);
  mapping_ = new modbus_mapping_t{};
  mapping_->nb_bits = static_cast<int>(ValveTerminalModel::kBits);
  mapping_->nb_input_bits = static_cast<int>(ValveTerminalModel::kBits);
  mapping_->nb_input_registers = static_cast<int>(ValveTerminalModel::kRegisters);
  mapping_->nb_registers = static_cast<int>(ValveTerminalModel::kRegisters);
  mapping_->tab_bits = model_.coils.data();
  mapping_->tab_input_bits = model_.discrete_inputs.data();
  mapping_->tab_input_registers = model_.input_registers.data();
  mapping_->tab_registers = model_.holding_registers.data();
}

ValveTerminalServer::~ValveTerminalServer() {
  stop();
  delete mapping_;  // points at the model's tables: not modbus_mapping_free
  modbus_free(ctx_);
}

Expected<std::uint16_t, int> ValveTerminalServer::start() {
  if (thread_.joinable()) return port_;
  auto port = listener_.open(opt_.port, 8);
  if (!port) return port;
  port_ = *port;
  stop_.store(false);
  thread_ = std::thread([this] { run(); });
  return port_;
}

void ValveTerminalServer::stop() {
  if (!thread_.joinable()) return;
  stop_.store(true);
  listener_.wake();
  thread_.join();
  for (auto& c : clients_) close_client(c);
  listener_.close();
}

void ValveTerminalServer::close_client(Client& c) {
  if (c.fd < 0) return;
  ::close(c.fd);
  c = Client{};
  clients_n_.fetch_sub(1);
}

void ValveTerminalServer::reply(Client& c) {
  std::lock_guard<std::mutex> lock(mu_);
  modbus_set_socket(ctx_, c.fd);
  if (modbus_reply(ctx_, c.query.data(), c.len, mapping_) < 0 && errno != EMBXILADD && errno != EMBXILVAL &&
      errno != EMBXILFUN) {
    c.pending = false;
    return close_client(c);
  }
  c.pending = false;
  requests_.fetch_add(1);
}

void ValveTerminalServer::serve(Client& c) {
  modbus_set_socket(ctx_, c.fd);
  const int rc = modbus_receive(ctx_, c.query.data());
  if (rc < 0) return close_client(c);
  if (rc == 0) return;  // not for us
  c.len = rc;
  bool slow = false;
  {
    std::lock_guard<std::mutex> lock(mu_);
    slow = model_.active(VtFault::SlowResponses);
  }
  if (slow) {
    c.pending = true;
    c.due = clock_.now() + opt_.slow_response;
    return;
  }
  reply(c);
}

void ValveTerminalServer::run() {
  std::array<pollfd, kMaxClients + 2> fds{};
  std::array<Client*, kMaxClients + 2> who{};
  while (!stop_.load()) {
    bool dropping = false;
    hal::Nanos next_due = -1;
    {
      std::lock_guard<std::mutex> lock(mu_);
      if (!opt_.external_time) model_.step(clock_.now());
      dropping = model_.active(VtFault::ConnectionDrop);
    }
    if (dropping || drop_once_.exchange(false))
      for (auto& c : clients_) close_client(c);

    std::size_t n = 0;
    fds[n++] = {listener_.wake_fd(), POLLIN, 0};
    fds[n++] = {listener_.listen_fd(), POLLIN, 0};
    for (auto& c : clients_) {
      if (c.fd < 0) continue;
      if (c.pending && (next_due < 0 || c.due < next_due)) next_due = c.due;
      who[n] = &c;
      fds[n++] = {c.fd, static_cast<short>(c.pending ? 0 : POLLIN), 0};
    }
    int timeout_ms = 2;
    if (next_due >= 0) {
      const hal::Nanos left = next_due - clock_.now();
      if (left <= 0) timeout_ms = 0;
    }
    if (::poll(fds.data(), n, timeout_ms) < 0 && errno != EINTR) break;
    if (fds[0].revents & POLLIN) break;  // stop

    if (fds[1].revents & POLLIN) {
      const int fd = ::accept4(listener_.listen_fd(), nullptr, nullptr, SOCK_CLOEXEC);
      if (fd >= 0) {
        accepted_.fetch_add(1);
        Client* slot = nullptr;
        for (auto& c : clients_)
          if (c.fd < 0) {
            slot = &c;
            break;
          }
        bool drop_now = false;
        {
          std::lock_guard<std::mutex> lock(mu_);
          drop_now = model_.active(VtFault::ConnectionDrop);
        }
        if (slot == nullptr || drop_now) {
          ::close(fd);
        } else {
          slot->fd = fd;
          clients_n_.fetch_add(1);
        }
      }
    }
    for (std::size_t i = 2; i < n; ++i) {
      Client& c = *who[i];
      if (c.fd < 0) continue;
      if (fds[i].revents & (POLLERR | POLLHUP | POLLNVAL)) {
        if (!(fds[i].revents & POLLIN)) {
          close_client(c);
          continue;
        }
      }
      if (fds[i].revents & POLLIN) serve(c);
    }
    const hal::Nanos t = clock_.now();
    for (auto& c : clients_)
      if (c.fd >= 0 && c.pending && t >= c.due) reply(c);
  }
}

}  // namespace ovicut::sim
