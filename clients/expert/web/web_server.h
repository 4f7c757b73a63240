// The rating page's HTTP side (cpp-httplib): serves the page's assets from the binary, pushes the
// queue and the acks to every open page by Server-Sent Events, and takes ratings by POST. Every
// value from the browser is validated here, never only in the page.
#pragma once

#include <atomic>
#include <memory>
#include <string>
#include <thread>

#include "clients/expert/rating_desk.h"

namespace httplib {
class Server;
}

namespace arl {

struct WebOptions {
  std::string host = "127.0.0.1";
  int port = 8080;    // 0: any free port
  std::string token;  // empty: no token (loopback only)
};

// "HOST:PORT" -> options; throws std::invalid_argument naming what is wrong.
WebOptions parseListen(const std::string& listen);

class WebServer {
 public:
  WebServer(RatingDesk& desk, WebOptions options);
  ~WebServer();
  WebServer(const WebServer&) = delete;
  WebServer& operator=(const WebServer&) = delete;

  // Binds (throws if it cannot) and serves on a thread of its own; returns the page's URL.
  std::string start();
  void stop();

 private:
  void routes();

  RatingDesk& desk_;
  WebOptions options_;
  std::unique_ptr<httplib::Server> server_;
  std::thread thread_;
  std::atomic<bool> stopping_{false};
};

}  // namespace arl
