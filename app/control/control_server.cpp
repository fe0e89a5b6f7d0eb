#include "app/control/control_server.hpp"

#include <poll.h>
#include <sys/eventfd.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <ctime>
#include <string_view>

#include "app/status/status_json.hpp"
#include "app/status/status_snapshot.hpp"

namespace ovicut::app {
namespace {
std::int64_t mono_ms() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1000 + ts.tv_nsec / 1'000'000;
}
std::int64_t wall_ns() {
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}
bool fill_addr(const std::string& path, sockaddr_un& a) {
  std::memset(&a, 0, sizeof a);
  a.sun_family = AF_UNIX;
  if (path.empty() || path.size() >= sizeof a.sun_path) return false;
  std::memcpy(a.sun_path, path.data(), path.size());
  return true;
}
bool blank(char c) { return c == ' ' || c == '\t' || c == '\r'; }
}  // namespace

ControlServer::ControlServer(std::string socket_path, const StatusPublisher* status)
    : path_(std::move(socket_path)), status_(status), json_(std::make_unique<char[]>(kStatusJsonMax)) {}

ControlServer::~ControlServer() { stop(); }

void ControlServer::set_timeouts(std::chrono::milliseconds reply, std::chrono::milliseconds idle) {
  if (reply.count() > 0) reply_timeout_ = reply;
  if (idle.count() > 0) idle_timeout_ = idle;
}

bool ControlServer::start(std::string* error) {
  if (thread_.joinable()) return true;
  auto fail = [&](const std::string& what, int err) {
    if (error) *error = path_ + ": " + what + (err ? std::string(": ") + std::strerror(err) : std::string());
    if (listen_fd_ >= 0) ::close(listen_fd_);
    if (wake_fd_ >= 0) ::close(wake_fd_);
    listen_fd_ = wake_fd_ = -1;
    return false;
  };
  sockaddr_un addr{};
  if (!fill_addr(path_, addr)) return fail("control socket path empty or longer than 107 bytes", 0);

  struct stat st {};
  if (::lstat(path_.c_str(), &st) == 0) {
    if (!S_ISSOCK(st.st_mode)) return fail("exists and is not a socket; not removing it", 0);
    const int probe = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
    const bool live = probe >= 0 && ::connect(probe, reinterpret_cast<sockaddr*>(&addr), sizeof addr) == 0;
    if (probe >= 0) ::close(probe);
    if (live) return fail("another controller is already listening on this control socket", 0);
    ::unlink(path_.c_str());  // stale: left by a controller that died
  }

  listen_fd_ = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC | SOCK_NONBLOCK, 0);
  if (listen_fd_ < 0) return fail("cannot create the control socket", errno);
  // Owner and group only, from the first instant (umask), and for certain (chmod).
  const mode_t old = ::umask(0117);
  const int b = ::bind(listen_fd_, reinterpret_cast<sockaddr*>(&addr), sizeof addr);
  const int bind_err = errno;
  ::umask(old);
  if (b != 0) return fail("cannot bind the control socket", bind_err);
  if (::chmod(path_.c_str(), 0660) != 0 || ::listen(listen_fd_, 16) != 0) {
    const int err = errno;
    ::unlink(path_.c_str());
    return fail("cannot listen on the control socket", err);
  }
  wake_fd_ = ::eventfd(0, EFD_CLOEXEC | EFD_NONBLOCK);
  if (wake_fd_ < 0) {
    const int err = errno;
    ::unlink(path_.c_str());
    return fail("cannot create an eventfd", err);
  }
  thread_ = std::thread([this] { loop(); });
  return true;
}

void ControlServer::stop() {
  if (!thread_.joinable()) return;
  const std::uint64_t one = 1;
  (void)!::write(wake_fd_, &one, sizeof one);
  thread_.join();
  for (Client& c : clients_) drop(c);
  ::close(listen_fd_);
  ::close(wake_fd_);
  listen_fd_ = wake_fd_ = -1;
  ::unlink(path_.c_str());
}

bool ControlServer::poll(ControlRequest& out) { return requests_q_.pop(out); }

void ControlServer::reply(std::uint32_t request_id, bool accepted, const char* text) {
  Reply r;
  r.id = request_id;
  r.accepted = accepted;
  if (text) copy_bounded(r.text, sizeof r.text, std::string_view(text, ::strnlen(text, sizeof r.text)));
  if (!replies_q_.push(r)) reply_overflow_.fetch_add(1, std::memory_order_relaxed);
}

void ControlServer::drop(Client& c) {
  if (c.fd >= 0 && c.counted) connected_.fetch_sub(1, std::memory_order_relaxed);
  if (c.fd >= 0) ::close(c.fd);
  c = Client{};
}

void ControlServer::answer(Client& c, const char* verdict, const char* text) {
  char line[kLineMax + 128];
  std::size_t n = 0;
  auto put = [&](const char* s) {
    for (; s && *s && n + 1 < sizeof line; ++s) line[n++] = *s;
  };
  put(verdict);
  if (text && *text) {
    put(" ");
    put(text);
  }
  line[n++] = '\n';
  (void)!::send(c.fd, line, n, MSG_NOSIGNAL | MSG_DONTWAIT);
  drop(c);
}

void ControlServer::handle_line(Client& c, std::int64_t now_ms) {
  std::string_view s(c.buf, c.len);
  while (!s.empty() && blank(s.front())) s.remove_prefix(1);
  while (!s.empty() && blank(s.back())) s.remove_suffix(1);
  ControlCommand cmd{};
  if (s.size() == 6 && (s[0] | 0x20) == 's' && (s[1] | 0x20) == 't' && (s[2] | 0x20) == 'a' && (s[3] | 0x20) == 't' &&
      (s[4] | 0x20) == 'u' && (s[5] | 0x20) == 's') {
    StatusSnapshot snap;
    if (status_ == nullptr || !status_->read(snap)) {
      answer(c, "error", "no status published yet");
      return;
    }
    StatusMeta m;
    m.pid = static_cast<std::int64_t>(::getpid());
    m.written_wall_ns = wall_ns();
    const std::size_t n = format_status_json(snap, m, json_.get(), kStatusJsonMax);
    (void)!::send(c.fd, json_.get(), n, MSG_NOSIGNAL | MSG_DONTWAIT);
    drop(c);
    return;
  }
  ControlRequest r;
  if (!parse_control_line(s, r)) {
    answer(c, "error",
           "unknown command (expected Reset, Start, Stop, Hold, Unhold, Suspend, Unsuspend, Abort, Clear, "
           "Acknowledge CODE or status, then optionally from SOURCE)");
    return;
  }
  cmd = r.command;
  r.id = next_id_++;
  if (next_id_ == 0) next_id_ = 1;
  if (!requests_q_.push(r)) {
    answer(c, "busy", "the controller's command queue is full; try again");
    return;
  }
  requests_.fetch_add(1, std::memory_order_relaxed);
  c.awaiting = true;
  c.id = r.id;
  c.command = cmd;
  c.deadline_ms = now_ms + reply_timeout_.count();
}

void ControlServer::accept_clients(std::int64_t now_ms) {
  for (int k = 0; k < 16; ++k) {  // bounded per wake-up
    const int fd = ::accept4(listen_fd_, nullptr, nullptr, SOCK_NONBLOCK | SOCK_CLOEXEC);
    if (fd < 0) return;
    Client* slot = nullptr;
    for (Client& c : clients_)
      if (c.fd < 0) {
        slot = &c;
        break;
      }
    if (slot == nullptr) {
      Client tmp;
      tmp.fd = fd;
      answer(tmp, "busy", "too many clients; try again");
      continue;
    }
    *slot = Client{};
    slot->fd = fd;
    slot->counted = true;
    connected_.fetch_add(1, std::memory_order_relaxed);
    slot->deadline_ms = now_ms + idle_timeout_.count();
  }
}

void ControlServer::read_client(Client& c, std::int64_t now_ms) {
  const ssize_t n = ::recv(c.fd, c.buf + c.len, kLineMax - c.len, MSG_DONTWAIT);
  if (n < 0) {
    if (errno != EAGAIN && errno != EINTR) drop(c);
    return;
  }
  if (n == 0) {  // EOF: what was said is the line
    if (c.len == 0) {
      drop(c);
      return;
    }
    handle_line(c, now_ms);
    return;
  }
  const std::size_t before = c.len;
  c.len += static_cast<std::size_t>(n);
  for (std::size_t i = before; i < c.len; ++i) {
    if (c.buf[i] == '\n') {
      c.len = i;
      handle_line(c, now_ms);
      return;
    }
  }
  if (c.len >= kLineMax) answer(c, "error", "request line too long");
}

void ControlServer::loop() {
  pollfd fds[2 + kMaxClients];
  Client* owner[2 + kMaxClients];
  for (;;) {
    nfds_t n = 0;
    fds[n++] = pollfd{wake_fd_, POLLIN, 0};
    fds[n++] = pollfd{listen_fd_, POLLIN, 0};
    bool awaiting = false;
    for (Client& c : clients_) {
      if (c.fd < 0) continue;
      awaiting = awaiting || c.awaiting;
      if (!c.awaiting) {
        owner[n] = &c;
        fds[n++] = pollfd{c.fd, POLLIN, 0};
      }
    }
    // Replies arrive through a queue the cycle fills without a system call:
    // poll it often while someone waits, rarely otherwise.
    const int rc = ::poll(fds, n, awaiting ? 2 : 100);
    if (rc > 0 && (fds[0].revents & POLLIN)) return;
    const std::int64_t now = mono_ms();
    if (rc > 0) {
      for (nfds_t i = 2; i < n; ++i)
        if (fds[i].revents & (POLLIN | POLLHUP | POLLERR)) read_client(*owner[i], now);
      if (fds[1].revents & POLLIN) accept_clients(now);
    }
    Reply r;
    for (int k = 0; k < 64 && replies_q_.pop(r); ++k) {
      bool matched = false;
      for (Client& c : clients_) {
        if (c.fd >= 0 && c.awaiting && c.id == r.id) {
          answer(c, r.accepted ? "ok" : "refused", r.text);
          matched = true;
          break;
        }
      }
      if (!matched) dropped_replies_.fetch_add(1, std::memory_order_relaxed);
    }
    for (Client& c : clients_) {
      if (c.fd < 0 || now < c.deadline_ms) continue;
      if (c.awaiting) {
        char t[96];
        const char* name = control_command_name(c.command);
        std::size_t k = 0;
        for (const char* p = name; *p && k < 20; ++p) t[k++] = *p;
        const char tail[] = " queued; no verdict from the controller yet";
        for (const char* p = tail; *p && k + 1 < sizeof t; ++p) t[k++] = *p;
        t[k] = '\0';
        answer(c, "pending", t);
      } else {
        drop(c);  // said nothing (or not a whole line) within the idle timeout
      }
    }
  }
}

}  // namespace ovicut::app
