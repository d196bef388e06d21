// The web view's server (tools/monitor/web_server.h) on 127.0.0.1, a free port each: the page
// and its data, frames pushed as server-sent events, requests for another host refused, the
// page self-contained, and --http's value checked.
#include "tools/monitor/web_server.h"

#include <gtest/gtest.h>
#include <httplib.h>

#include <chrono>
#include <thread>

namespace dnmpc::monitor {
namespace {

TEST(WebServer, ServesThePageTheFleetAndTheNewestFrame) {
  WebServer server({"127.0.0.1", 0}, R"({"mode":"live"})");
  ASSERT_GT(server.port(), 0);
  EXPECT_EQ(server.url(), "http://127.0.0.1:" + std::to_string(server.port()) + "/");
  httplib::Client client("127.0.0.1", server.port());
  auto page = client.Get("/");
  ASSERT_TRUE(page);
  EXPECT_EQ(page->status, 200);
  EXPECT_EQ(page->body, monitorPage());
  EXPECT_EQ(page->get_header_value("Content-Type"), "text/html; charset=utf-8");
  auto meta = client.Get("/meta");
  ASSERT_TRUE(meta);
  EXPECT_EQ(meta->body, R"({"mode":"live"})");
  EXPECT_EQ(client.Get("/frame")->body, "null");
  server.publish(R"({"step":4})");
  EXPECT_EQ(client.Get("/frame")->body, R"({"step":4})");
  server.setFrames("[1,2]", "2");
  EXPECT_EQ(client.Get("/frames")->body, "[1,2]");
  EXPECT_EQ(client.Get("/nothing")->status, 404);
}

// A client of /events gets the newest frame at once, then each new one.
TEST(WebServer, EventsPushEveryNewFrame) {
  WebServer server({"127.0.0.1", 0}, "{}");
  server.publish(R"({"step":1})");
  httplib::Client client("127.0.0.1", server.port());
  std::string received;
  std::thread publisher([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    server.publish(R"({"step":2})");
  });
  auto response = client.Get("/events", [&](const char* data, std::size_t length) {
    received.append(data, length);
    return received.find(R"({"step":2})") == std::string::npos;  // stop once step 2 came
  });
  publisher.join();
  EXPECT_NE(received.find("data: {\"step\":1}\n\n"), std::string::npos) << received;
  EXPECT_NE(received.find("data: {\"step\":2}\n\n"), std::string::npos) << received;
}

// DNS rebinding: a page of another site that resolves its name to 127.0.0.1 sends its own
// Host header, and is refused.
TEST(WebServer, ARequestForAnotherHostIsRefused) {
  WebServer server({"127.0.0.1", 0}, "{}");
  httplib::Client client("127.0.0.1", server.port());
  auto refused = client.Get("/meta", {{"Host", "evil.example:" + std::to_string(server.port())}});
  ASSERT_TRUE(refused);
  EXPECT_EQ(refused->status, 403);
  auto allowed = client.Get("/meta", {{"Host", "localhost:" + std::to_string(server.port())}});
  ASSERT_TRUE(allowed);
  EXPECT_EQ(allowed->status, 200);
}

TEST(WebServer, APortInUseIsAClearError) {
  WebServer first({"127.0.0.1", 0}, "{}");
  try {
    WebServer second({"127.0.0.1", first.port()}, "{}");
    FAIL() << "a second server on the same port";
  } catch (const std::runtime_error& error) {
    EXPECT_NE(std::string(error.what()).find("cannot listen on 127.0.0.1:" +
                                             std::to_string(first.port())),
              std::string::npos)
        << error.what();
  }
}

// No CDN, no internet: the page refers to no other site and loads no file.
TEST(WebServer, ThePageIsSelfContained) {
  const std::string& page = monitorPage();
  EXPECT_EQ(page.find("://"), std::string::npos);
  EXPECT_EQ(page.find(" src="), std::string::npos);
  EXPECT_EQ(page.find("<link"), std::string::npos);
  EXPECT_NE(page.find("new EventSource(\"/events\")"), std::string::npos);
}

TEST(WebServer, HttpAddressesAreChecked) {
  const HttpAddress address = parseHttpAddress("127.0.0.1:8080");
  EXPECT_EQ(address.host, "127.0.0.1");
  EXPECT_EQ(address.port, 8080);
  EXPECT_EQ(parseHttpAddress("0.0.0.0:0").port, 0);
  auto message = [](const std::string& text) {
    try {
      parseHttpAddress(text);
    } catch (const std::invalid_argument& error) {
      return std::string(error.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message("8080").find("expected HOST:PORT"), std::string::npos);
  EXPECT_NE(message("localhost:8080").find("expected an IPv4 address in dotted form"),
            std::string::npos);
  EXPECT_NE(message("127.0.0.1:65536").find("expected a port 0..65535"), std::string::npos);
  EXPECT_NE(message("127.0.0.1:80a").find("found '80a'"), std::string::npos);
  EXPECT_NE(message("127.0.0.1:").find("expected a port"), std::string::npos);
}

}  // namespace
}  // namespace dnmpc::monitor
