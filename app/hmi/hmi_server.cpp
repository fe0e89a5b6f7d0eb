#include "app/hmi/hmi_server.hpp"

#include <civetweb.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <deque>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <utility>

#include "app/calibration/calib_json.hpp"
#include "app/control/control_client.hpp"
#include "app/control/control_request.hpp"
#include "app/status/status_json.hpp"
#include "app/hmi/hmi_assets.hpp"
#include "app/hmi/hmi_view.hpp"

namespace ovicut::hmi {
namespace {

constexpr long long kMaxBody = 512;

std::int64_t mono_ms() {
  return std::chrono::duration_cast<std::chrono::milliseconds>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}
std::int64_t wall_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch())
      .count();
}

const char* reason_phrase(int code) {
  switch (code) {
    case 200:
      return "OK";
    case 202:
      return "Accepted";
    case 400:
      return "Bad Request";
    case 401:
      return "Unauthorized";
    case 403:
      return "Forbidden";
    case 404:
      return "Not Found";
    case 405:
      return "Method Not Allowed";
    case 408:
      return "Request Timeout";
    case 409:
      return "Conflict";
    case 411:
      return "Length Required";
    case 413:
      return "Payload Too Large";
    case 429:
      return "Too Many Requests";
    case 503:
      return "Service Unavailable";
    default:
      return "Error";
  }
}

// Every answer: no caching, no framing by other sites, no sniffing, scripts
// and styles from this server only.
int send(mg_connection* c, int code, const char* type, std::string_view body, const std::string& extra = {}) {
  mg_printf(c,
            "HTTP/1.1 %d %s\r\nContent-Type: %s\r\nContent-Length: %zu\r\nCache-Control: no-store\r\n"
            "X-Content-Type-Options: nosniff\r\nX-Frame-Options: DENY\r\nReferrer-Policy: no-referrer\r\n"
            "Content-Security-Policy: default-src 'self'; img-src 'self'; frame-ancestors 'none'\r\n"
            "%sConnection: close\r\n\r\n",
            code, reason_phrase(code), type, body.size(), extra.c_str());
  if (!body.empty()) mg_write(c, body.data(), body.size());
  return code;
}

int send_json(mg_connection* c, int code, const nlohmann::json& j, const std::string& extra = {}) {
  return send(c, code, "application/json", j.dump() + "\n", extra);
}

int send_error(mg_connection* c, int code, const std::string& what, const std::string& extra = {}) {
  return send_json(c, code, {{"error", what}}, extra);
}

int civet_handler(mg_connection* c, void* self) { return static_cast<HmiServer*>(self)->handle(c); }

int civet_log(const mg_connection*, const char*) { return 1; }  // civetweb's own log lines: not on stderr

}  // namespace

HmiServer::HmiServer(HmiOptions o, const app::StatusPublisher& status)
    : o_(std::move(o)), status_(status), gate_(o_.token) {}

HmiServer::~HmiServer() { stop(); }

std::string HmiServer::url() const {
  const auto colon = o_.listen.rfind(':');
  return "http://" + o_.listen.substr(0, colon) + ":" + std::to_string(port_) + "/";
}

bool HmiServer::start(std::string* error) {
  if (ctx_ != nullptr) return true;
  static const unsigned init = mg_init_library(0);
  (void)init;
  const std::string threads = std::to_string(o_.threads);
  const std::string timeout = std::to_string(o_.request_timeout_ms);
  // No document root (nothing from the disk but what handle() chooses), no
  // CORS headers (another site's page may not read this one's answers), no
  // keep-alive (a connection is one request: a worker is never held idle).
  const char* options[] = {"listening_ports",
                           o_.listen.c_str(),
                           "num_threads",
                           threads.c_str(),
                           "request_timeout_ms",
                           timeout.c_str(),
                           "max_request_size",
                           "8192",
                           "connection_queue",
                           "64",
                           "listen_backlog",
                           "128",
                           "enable_keep_alive",
                           "no",
                           "access_control_allow_origin",
                           "",
                           "access_control_allow_methods",
                           "",
                           "access_control_allow_headers",
                           "",
                           "enable_directory_listing",
                           "no",
                           "linger_timeout_ms",
                           "500",
                           nullptr};
  mg_callbacks cb{};
  cb.log_message = civet_log;
  stop_ = false;
  ctx_ = mg_start(&cb, this, options);
  if (ctx_ == nullptr) {
    if (error) *error = o_.listen + ": cannot listen (address in use, or not an address of this machine)";
    return false;
  }
  mg_server_port ports[2]{};
  if (mg_get_server_ports(ctx_, 2, ports) >= 1) port_ = ports[0].port;
  mg_set_request_handler(ctx_, "/", civet_handler, this);
  watcher_ = std::thread([this] { watch(); });
  return true;
}

void HmiServer::stop() {
  if (ctx_ == nullptr) return;
  stop_ = true;
  view_cv_.notify_all();
  mg_stop(ctx_);  // joins the workers (the live streams see stop_)
  ctx_ = nullptr;
  if (watcher_.joinable()) watcher_.join();
}

// The watcher: reads the latest snapshot, keeps the alarm board, and builds
// the page's view once per period for every client.
void HmiServer::watch() {
  std::deque<std::pair<std::int64_t, std::uint64_t>> completed;  // (wall ns, carcasses completed), the last hour
  std::uint64_t last_seq = 0;
  std::size_t last_board = 0;
  while (!stop_) {
    app::StatusSnapshot s;
    if (status_.read(s)) {
      const std::int64_t now = wall_ns();
      board_.update(s, now);
      completed.emplace_back(now, s.carcasses_completed);
      while (!completed.empty() && now - completed.front().first > 3'600'000'000'000LL) completed.pop_front();
      ViewExtras x;
      x.read_only = !gate_.has_token();
      const double span_h = static_cast<double>(now - completed.front().first) / 3.6e12;
      const auto done = static_cast<double>(s.carcasses_completed - completed.front().second);
      x.carcasses_per_hour = span_h > 0.05 && done > 0 ? done / span_h
                             : s.last_cycle_time_s > 0 ? 3600.0 / s.last_cycle_time_s
                                                       : 0.0;
      const auto alarms = board_.alarms();
      std::size_t board_hash = alarms.size();
      for (const auto& a : alarms) board_hash = board_hash * 31 + a.code.size() + (a.acknowledged ? 7 : 0);
      if (s.sequence != last_seq || board_hash != last_board) {
        app::StatusMeta m;
        m.pid = static_cast<std::int64_t>(::getpid());
        m.written_wall_ns = now;
        std::string v = view_json(s, m, alarms, x);
        {
          std::lock_guard<std::mutex> lock(view_mu_);
          view_ = std::move(v);
          ++view_version_;
        }
        view_cv_.notify_all();
        last_seq = s.sequence;
        last_board = board_hash;
      }
    }
    std::unique_lock<std::mutex> lock(view_mu_);
    view_cv_.wait_for(lock, std::chrono::milliseconds(o_.status_period_ms), [this] { return stop_.load(); });
  }
}

std::string HmiServer::latest_view(std::uint64_t* version) {
  std::lock_guard<std::mutex> lock(view_mu_);
  if (version) *version = view_version_;
  return view_;
}

int HmiServer::handle(mg_connection* c) {
  const mg_request_info* ri = mg_get_request_info(c);
  const std::string_view method = ri->request_method ? ri->request_method : "";
  const std::string_view uri = ri->local_uri ? ri->local_uri : "";
  if (uri == "/api/command") return serve_command(c);
  if (method != "GET") return send_error(c, 405, "only GET here", "Allow: GET\r\n");
  if (uri == "/api/status") return serve_status(c);
  if (uri == "/api/events") return serve_events(c);
  if (uri == "/api/calibration") return serve_calibration(c);
  if (uri == "/api/plan/latest.svg") return serve_plan(c);
  if (const HmiAsset* a = find_hmi_asset(uri == "/" ? "/index.html" : uri))
    return send(c, 200, a->mime, std::string_view(reinterpret_cast<const char*>(a->data), a->size));
  return send_error(c, 404, "no such page");
}

int HmiServer::serve_status(mg_connection* c) {
  app::StatusSnapshot s;
  if (!status_.read(s)) return send_error(c, 503, "no status published yet");
  app::StatusMeta m;  // as the control socket's `status` answers it
  m.pid = static_cast<std::int64_t>(::getpid());
  m.written_wall_ns = wall_ns();
  char buf[app::kStatusJsonMax];
  const std::size_t n = app::format_status_json(s, m, buf, sizeof buf);
  return send(c, 200, "application/json", std::string_view(buf, n));
}

int HmiServer::serve_events(mg_connection* c) {
  // Bounded: each stream holds a worker; the rest stay for requests.
  if (streams_.fetch_add(1) >= o_.max_streams) {
    streams_.fetch_sub(1);
    return send_error(c, 503, "too many live pages; try again", "Retry-After: 5\r\n");
  }
  mg_printf(c,
            "HTTP/1.1 200 OK\r\nContent-Type: text/event-stream\r\nCache-Control: no-store\r\n"
            "X-Content-Type-Options: nosniff\r\nConnection: close\r\n\r\nretry: 1000\n\n");
  std::uint64_t sent = 0;
  auto last_write = std::chrono::steady_clock::now();
  while (!stop_) {
    std::uint64_t version = 0;
    std::string v;
    {
      std::unique_lock<std::mutex> lock(view_mu_);
      view_cv_.wait_for(lock, std::chrono::milliseconds(1000), [&] { return stop_ || view_version_ != sent; });
      if (stop_) break;
      version = view_version_;
      if (version != sent) v = view_;
    }
    int rc = 1;
    if (!v.empty()) {
      const std::string msg = "data: " + v + "\n\n";
      rc = mg_write(c, msg.data(), msg.size());
      sent = version;
      last_write = std::chrono::steady_clock::now();
    } else if (std::chrono::steady_clock::now() - last_write > std::chrono::seconds(5)) {
      rc = mg_write(c, ":\n\n", 3);  // a comment: finds clients that have gone
      last_write = std::chrono::steady_clock::now();
    }
    if (rc <= 0) break;
  }
  streams_.fetch_sub(1);
  return 200;
}

int HmiServer::serve_command(mg_connection* c) {
  const mg_request_info* ri = mg_get_request_info(c);
  if (std::string_view(ri->request_method ? ri->request_method : "") != "POST")
    return send_error(c, 405, "commands are POSTed", "Allow: POST\r\n");
  const std::string address = ri->remote_addr;
  int retry = 0;
  const char* auth = mg_get_header(c, "Authorization");
  switch (gate_.check(auth ? auth : "", address, mono_ms(), &retry)) {
    case TokenVerdict::Ok:
      break;
    case TokenVerdict::NoToken:
      return send_error(c, 403, "this HMI is read-only: no [hmi] token_file is configured");
    case TokenVerdict::Missing:
      return send_error(c, 401, "log in first (Authorization: Bearer TOKEN)", "WWW-Authenticate: Bearer\r\n");
    case TokenVerdict::Wrong:
      return send_error(c, 401, "wrong token", "WWW-Authenticate: Bearer\r\n");
    case TokenVerdict::BackedOff:
      return send_error(c, 429, "too many wrong tokens from " + address + "; wait " + std::to_string(retry) + " s",
                        "Retry-After: " + std::to_string(retry) + "\r\n");
  }
  if (ri->content_length < 0) return send_error(c, 411, "Content-Length required");
  if (ri->content_length > kMaxBody)
    return send_error(c, 413, "a command is at most " + std::to_string(kMaxBody) + " bytes");
  char body[kMaxBody + 1];
  long long got = 0;
  const std::int64_t deadline = mono_ms() + o_.request_timeout_ms;
  while (got < ri->content_length && mono_ms() < deadline) {
    const int n = mg_read(c, body + got, static_cast<std::size_t>(ri->content_length - got));
    if (n <= 0) break;
    got += n;
  }
  if (got < ri->content_length) return send_error(c, 408, "the command did not arrive in time");
  const auto j = nlohmann::json::parse(std::string_view(body, static_cast<std::size_t>(got)), nullptr, false);
  if (!j.is_object() || !j.contains("command") || !j["command"].is_string())
    return send_error(c, 400, "expected {\"command\": \"Start\"}");
  const std::string name = j["command"].get<std::string>();
  app::ControlCommand cmd{};
  if (name.size() > 20 || !app::parse_control_command(name, cmd))
    return send_error(c, 400,
                      "unknown command (expected Reset, Start, Stop, Hold, Unhold, Suspend, Unsuspend, Abort, Clear, "
                      "Acknowledge, Calibrate or CalibrationRollback)");
  const std::string source = "hmi " + address + ":" + std::to_string(ri->remote_port);
  std::string line = app::control_command_name(cmd);
  std::string alarm;
  if (cmd == app::ControlCommand::Acknowledge) {
    if (!j.contains("alarm") || !j["alarm"].is_string()) return send_error(c, 400, "Acknowledge needs \"alarm\"");
    alarm = j["alarm"].get<std::string>();
    if (alarm.empty() || alarm.size() >= app::kControlAlarmSize ||
        !std::all_of(alarm.begin(), alarm.end(), [](char ch) { return (ch >= 'A' && ch <= 'Z') || ch == '_'; }))
      return send_error(c, 400, "not an alarm code");
    line += " " + alarm;
  }
  line += " from " + source;
  std::string reply;
  const auto r = app::send_control_command(o_.control_socket, line, reply, 3000);
  if (r != app::ControlSendResult::Ok)
    return send_error(c, 503, "the controller does not answer on its control socket");
  const auto space = reply.find(' ');
  const std::string verdict = reply.substr(0, space);
  const std::string text = space == std::string::npos ? std::string() : reply.substr(space + 1);
  nlohmann::json out = {{"command", app::control_command_name(cmd)}, {"verdict", verdict}, {"text", text}};
  if (verdict == "ok") {
    if (!alarm.empty()) board_.acknowledge(alarm, source);
    view_cv_.notify_all();
    return send_json(c, 200, out);
  }
  if (verdict == "refused") return send_json(c, 409, out);
  if (verdict == "pending") return send_json(c, 202, out);
  if (verdict == "busy") return send_json(c, 503, out);
  return send_json(c, 400, out);
}

int HmiServer::serve_calibration(mg_connection* c) {
  nlohmann::json j = {{"file", o_.calibration_file}, {"max_age_days", o_.calibration.max_age_days}};
  auto f = app::read_calib_json(o_.calibration_file);
  if (!f) {
    j["valid"] = false;
    j["error"] = f.error().what;
    return send_json(c, 200, j);
  }
  const auto now = std::chrono::system_clock::now();
  const auto v = app::check_validity(*f, o_.calibration, now);
  j["valid"] = static_cast<bool>(v);
  if (!v) j["error"] = v.error();
  j["date"] = f->date;
  if (auto t = app::parse_iso8601_utc(f->date))
    j["age_days"] = std::chrono::duration<double>(now - *t).count() / 86400.0;
  j["residual_rms"] = {{"rotation_deg", f->rms_rot_deg}, {"translation_mm", f->rms_mm}};
  j["limits"] = {{"rotation_deg", o_.calibration.max_residual_rot_deg},
                 {"translation_mm", o_.calibration.max_residual_mm}};
  j["samples"] = f->samples;
  j["samples_total"] = f->samples_total;
  j["method"] = f->method;
  return send_json(c, 200, j);
}

int HmiServer::serve_plan(mg_connection* c) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::path best;
  fs::file_time_type best_t{};
  for (fs::directory_iterator it(o_.plan_dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string n = it->path().filename().string();
    if (n.rfind("carcass-", 0) != 0 || n.size() < 9 || n.substr(n.size() - 9) != ".plan.svg") continue;
    const auto t = it->last_write_time(ec);
    if (!ec && (best.empty() || t > best_t)) {
      best = it->path();
      best_t = t;
    }
  }
  if (best.empty()) return send_error(c, 404, "no plan yet");
  std::ifstream in(best, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return send(c, 200, "image/svg+xml", ss.str(), "X-Plan-File: " + best.filename().string() + "\r\n");
}

}  // namespace ovicut::hmi
