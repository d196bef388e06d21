// Headless Chromium (Debian's chromium package, in tools/setup.sh) for the web view's tests:
// the page's DOM once it has run (--dump-dom) and a screenshot. Nothing leaves the machine:
// Chromium's own background traffic is switched off, every host name but 127.0.0.1 resolves
// to nothing, and anything not for loopback would go to a proxy on 127.0.0.1:9, where nothing
// listens. --virtual-time-budget makes Chromium dump the page as soon as nothing is loading any
// more (the live page stops listening after ?frames=N), within that much page time.
#pragma once

#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <map>
#include <regex>
#include <string>
#include <vector>

#include "tests/support/run_files.h"
#include "tools/launch/child_process.h"

namespace dnmpc::testing {

inline constexpr const char* kChromiumPath = "/usr/bin/chromium";

inline std::vector<std::string> chromiumArguments(const std::string& profile_directory) {
  return {kChromiumPath,
          "--headless",
          "--no-sandbox",  // the tests may run as root
          "--disable-gpu",
          "--no-first-run",
          "--no-default-browser-check",
          "--disable-background-networking",
          "--disable-component-update",
          "--disable-sync",
          "--disable-extensions",
          "--disable-default-apps",
          "--disable-domain-reliability",
          "--disable-breakpad",
          "--no-pings",
          "--disable-features=Translate,OptimizationHints,MediaRouter,AutofillServerCommunication",
          "--proxy-server=127.0.0.1:9",
          "--host-resolver-rules=MAP * ~NOTFOUND , EXCLUDE 127.0.0.1",
          "--user-data-dir=" + profile_directory,
          "--window-size=1400,800",
          "--virtual-time-budget=15000"};
}

// Runs Chromium on `url` with `extra` arguments; its stdout is returned, empty (and a test
// failure) when it did not end within a minute or failed.
inline std::string runChromium(const std::string& work_directory, const std::string& url,
                               const std::vector<std::string>& extra) {
  if (!std::filesystem::exists(kChromiumPath)) {
    ADD_FAILURE() << kChromiumPath << " is missing: run tools/setup.sh (it installs chromium)";
    return "";
  }
  static int runs = 0;
  const std::string base = work_directory + "/chromium_" + std::to_string(++runs);
  ChildSpec spec;
  spec.name = "chromium";
  spec.argv = chromiumArguments(base + "_profile");
  spec.argv.insert(spec.argv.end(), extra.begin(), extra.end());
  spec.argv.push_back(url);
  spec.output_path = base + ".out";
  ChildProcess chromium(spec);
  if (!chromium.waitFor(std::chrono::seconds(60))) {
    ADD_FAILURE() << "chromium did not end within 60 s on " << url;
    return "";
  }
  const std::string output = readFile(spec.output_path);
  EXPECT_EQ(chromium.exitCode(), 0) << output;
  return output;
}

// A vehicle as the page drew it (tools/monitor/web/monitor.html: #drawn span.vehicle).
struct DrawnVehicle {
  int id = 0;
  long step = 0;
  double x_m = 0.0, y_m = 0.0, px = 0.0, py = 0.0;
};

struct DrawnPage {
  std::map<std::string, std::string> attributes;  // #drawn's data-* (without "data-")
  std::vector<DrawnVehicle> vehicles;
};

// The #drawn element of a dumped DOM.
inline DrawnPage drawnPage(const std::string& dom) {
  DrawnPage page;
  std::smatch drawn;
  if (!std::regex_search(dom, drawn, std::regex(R"(<div id="drawn"([^>]*)>(.*?)</div>)"))) {
    return page;
  }
  const std::string attributes = drawn[1];
  const std::regex attribute(R"re(data-([a-z-]+)="([^"]*)")re");
  for (auto it = std::sregex_iterator(attributes.begin(), attributes.end(), attribute);
       it != std::sregex_iterator(); ++it) {
    page.attributes[(*it)[1]] = (*it)[2];
  }
  const std::string spans = drawn[2];
  const std::regex span(R"(<span class="vehicle"([^>]*)></span>)");
  for (auto it = std::sregex_iterator(spans.begin(), spans.end(), span);
       it != std::sregex_iterator(); ++it) {
    const std::string text = (*it)[1];
    std::map<std::string, std::string> values;
    for (auto a = std::sregex_iterator(text.begin(), text.end(), attribute);
         a != std::sregex_iterator(); ++a) {
      values[(*a)[1]] = (*a)[2];
    }
    DrawnVehicle vehicle;
    vehicle.id = std::stoi(values.at("id"));
    vehicle.step = std::stol(values.at("step"));
    vehicle.x_m = std::stod(values.at("x-m"));
    vehicle.y_m = std::stod(values.at("y-m"));
    vehicle.px = std::stod(values.at("px"));
    vehicle.py = std::stod(values.at("py"));
    page.vehicles.push_back(vehicle);
  }
  return page;
}

}  // namespace dnmpc::testing
