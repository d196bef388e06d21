// dnmpc-monitor's web view: one page (tools/monitor/web/monitor.html, compiled in) and its
// data, served by cpp-httplib (Debian's libcpp-httplib-dev; no HTTP parsing of our own):
//   GET /        the page (HTML, its script and style inline: nothing is fetched elsewhere)
//   GET /meta    the fleet (snapshot_json.h metaJson)
//   GET /frame   the newest frame (JSON), for scripts
//   GET /events  live: server-sent events, one "data: FRAME" per new frame; a client that is
//                slow skips frames (only the newest is ever sent), it never holds up the fleet
//   GET /frames  replay: every frame of the run, as one JSON array
// Bound to the address it is given (127.0.0.1 unless the user says otherwise). On a loopback
// address a request whose Host header is not that address (or localhost) is refused (403), so
// that a web page from elsewhere cannot read the fleet through DNS rebinding.
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

namespace httplib {
class Server;
}

namespace dnmpc::monitor {

// "HOST:PORT" with HOST an IPv4 address in dotted form and PORT 0..65535 (0: any free port).
struct HttpAddress {
  std::string host = "127.0.0.1";
  int port = 0;
};
// Throws std::invalid_argument naming the value and what was expected.
HttpAddress parseHttpAddress(const std::string& text);

// The page, as compiled in.
const std::string& monitorPage();

class WebServer {
 public:
  // Binds and starts serving on a thread of its own. Throws std::runtime_error when the
  // address cannot be bound (in use, not this machine's).
  WebServer(const HttpAddress& address, std::string meta_json);
  ~WebServer();
  WebServer(const WebServer&) = delete;
  WebServer& operator=(const WebServer&) = delete;

  int port() const { return port_; }
  std::string url() const;

  // Live: the newest frame, sent to every /events client.
  void publish(std::string frame_json);
  // Replay: every frame, for /frames (and the last one for /frame).
  void setFrames(std::string frames_json, std::string last_frame_json);

  std::uint64_t requests() const { return requests_.load(); }
  int eventClients() const { return event_clients_.load(); }

 private:
  bool hostAllowed(const std::string& host_header) const;

  HttpAddress address_;
  std::string meta_json_;
  std::unique_ptr<httplib::Server> server_;
  int port_ = 0;
  std::thread thread_;
  mutable std::mutex mutex_;
  std::condition_variable frame_changed_;
  std::string frame_json_ = "null";
  std::string frames_json_ = "[]";
  std::uint64_t frame_version_ = 0;
  bool stopping_ = false;
  std::atomic<std::uint64_t> requests_{0};
  std::atomic<int> event_clients_{0};
};

}  // namespace dnmpc::monitor
