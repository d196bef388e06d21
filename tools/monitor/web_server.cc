#include "tools/monitor/web_server.h"

#include <arpa/inet.h>
#include <httplib.h>

#include <chrono>
#include <stdexcept>
#include <utility>

#include "tools/monitor/monitor_page.h"

namespace dnmpc::monitor {
namespace {

// An /events client is sent a comment this often when nothing new came, so that a client that
// left is noticed (the write fails) and its thread freed.
constexpr std::chrono::seconds kKeepAlivePeriod{1};

bool isLoopback(const std::string& host) { return host.rfind("127.", 0) == 0; }

}  // namespace

HttpAddress parseHttpAddress(const std::string& text) {
  const auto colon = text.rfind(':');
  if (colon == std::string::npos) {
    throw std::invalid_argument("--http: expected HOST:PORT (e.g. 127.0.0.1:8080), found '" +
                                text + "'");
  }
  HttpAddress address;
  address.host = text.substr(0, colon);
  const std::string port = text.substr(colon + 1);
  in_addr parsed{};
  if (inet_pton(AF_INET, address.host.c_str(), &parsed) != 1) {
    throw std::invalid_argument("--http: expected an IPv4 address in dotted form before ':' "
                                "(e.g. 127.0.0.1), found '" + address.host + "'");
  }
  const bool digits = !port.empty() && port.size() <= 5 &&
                      port.find_first_not_of("0123456789") == std::string::npos;
  if (!digits || std::stoi(port) > 65535) {
    throw std::invalid_argument("--http: expected a port 0..65535 after ':' (0: any free port), "
                                "found '" + port + "'");
  }
  address.port = std::stoi(port);
  return address;
}

const std::string& monitorPage() {
  static const std::string page(kMonitorPage);
  return page;
}

WebServer::WebServer(const HttpAddress& address, std::string meta_json)
    : address_(address), meta_json_(std::move(meta_json)),
      server_(std::make_unique<httplib::Server>()) {
  httplib::Server& server = *server_;
  // SO_REUSEADDR only: cpp-httplib's default adds SO_REUSEPORT, with which a second monitor on
  // the same port would share it silently instead of being told the port is in use.
  server.set_socket_options([](socket_t socket) {
    int yes = 1;
    setsockopt(socket, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
  });
  server.set_pre_routing_handler([this](const httplib::Request& request,
                                        httplib::Response& response) {
    ++requests_;
    if (!hostAllowed(request.get_header_value("Host"))) {
      response.status = 403;
      response.set_content("dnmpc-monitor: this page is served to " + url() + " only\n",
                           "text/plain");
      return httplib::Server::HandlerResponse::Handled;
    }
    response.set_header("Cache-Control", "no-store");
    return httplib::Server::HandlerResponse::Unhandled;
  });
  server.Get("/", [](const httplib::Request&, httplib::Response& response) {
    response.set_content(monitorPage(), "text/html; charset=utf-8");
  });
  server.Get("/meta", [this](const httplib::Request&, httplib::Response& response) {
    response.set_content(meta_json_, "application/json");
  });
  server.Get("/frame", [this](const httplib::Request&, httplib::Response& response) {
    std::lock_guard<std::mutex> lock(mutex_);
    response.set_content(frame_json_, "application/json");
  });
  server.Get("/frames", [this](const httplib::Request&, httplib::Response& response) {
    std::lock_guard<std::mutex> lock(mutex_);
    response.set_content(frames_json_, "application/json");
  });
  server.Get("/events", [this](const httplib::Request&, httplib::Response& response) {
    ++event_clients_;
    auto sent_version = std::make_shared<std::uint64_t>(0);
    response.set_chunked_content_provider(
        "text/event-stream",
        [this, sent_version](std::size_t /*offset*/, httplib::DataSink& sink) {
          std::string chunk;
          {
            std::unique_lock<std::mutex> lock(mutex_);
            frame_changed_.wait_for(lock, kKeepAlivePeriod, [&] {
              return stopping_ || (frame_version_ != *sent_version && frame_version_ > 0);
            });
            if (stopping_) return false;
            if (frame_version_ != *sent_version && frame_version_ > 0) {
              *sent_version = frame_version_;
              chunk = "data: " + frame_json_ + "\n\n";
            } else {
              chunk = ": waiting\n\n";
            }
          }
          return sink.write(chunk.data(), chunk.size());
        },
        [this](bool /*success*/) { --event_clients_; });
  });

  if (address_.port == 0) {
    port_ = server.bind_to_any_port(address_.host);
  } else {
    port_ = server.bind_to_port(address_.host, address_.port) ? address_.port : -1;
  }
  if (port_ <= 0) {
    throw std::runtime_error("--http: cannot listen on " + address_.host + ":" +
                             std::to_string(address_.port) +
                             " (port in use, or not an address of this machine)");
  }
  thread_ = std::thread([this] { server_->listen_after_bind(); });
  // Until it listens, stop() would not stop it (and the destructor would wait forever).
  while (!server_->is_running()) std::this_thread::sleep_for(std::chrono::milliseconds(1));
}

WebServer::~WebServer() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
  }
  frame_changed_.notify_all();
  server_->stop();
  if (thread_.joinable()) thread_.join();
}

std::string WebServer::url() const {
  return "http://" + address_.host + ":" + std::to_string(port_) + "/";
}

bool WebServer::hostAllowed(const std::string& host_header) const {
  if (!isLoopback(address_.host)) return true;
  const std::string port = ":" + std::to_string(port_);
  return host_header == address_.host + port || host_header == "localhost" + port;
}

void WebServer::publish(std::string frame_json) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    frame_json_ = std::move(frame_json);
    ++frame_version_;
  }
  frame_changed_.notify_all();
}

void WebServer::setFrames(std::string frames_json, std::string last_frame_json) {
  std::lock_guard<std::mutex> lock(mutex_);
  frames_json_ = std::move(frames_json);
  frame_json_ = std::move(last_frame_json);
}

}  // namespace dnmpc::monitor
