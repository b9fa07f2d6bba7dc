#pragma once
// The HTTP + WebSocket server of `rsms view` (Boost.Beast on the process's Asio runtime).
//   GET /                        the page (index.html)
//   GET /view.js, /view.css      its script and style (embedded at build time, or from web_dir)
//   GET /dygraphs/<file>         the charting library from Debian's libjs-dygraphs (dygraphs_dir): nothing is
//                                fetched from the internet
//   GET /ws (WebSocket upgrade)  live updates, one JSON text message each (tools/view/docs/README.md)
// Every browser has its own strand and its own bounded queue (client_queue.hpp): broadcast() never waits for a
// browser, and a slow or gone one costs only its queue (and the small socket send buffer set here).
#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>

#include <atomic>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>
#include <vector>

namespace rsms::view {

struct WebServerOptions {
  std::string bind_address = "127.0.0.1";        // loopback unless asked: the telemetry network is a choice
  std::uint16_t port = 8080;                     // 0: any free port (tests), see WebServer::port()
  std::string web_dir;                           // empty: the embedded page (web_assets.hpp); else a folder with it
  std::string dygraphs_dir = RSMS_DYGRAPHS_DIR;  // Debian libjs-dygraphs: /usr/share/javascript/dygraphs
  std::size_t client_queue = 64;                 // messages waiting per browser (6.4 s of updates at 10/s)
  int socket_send_buffer = 65536;                // bytes of kernel buffer per browser (SO_SNDBUF)
};

// The server could not start: the address or port is bad or taken; the message names them.
struct WebServerError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// One browser as the server counts it.
struct ClientStats {
  std::uint64_t id = 0;
  std::string peer;           // address:port
  std::uint64_t sent = 0;     // messages written to the socket
  std::uint64_t dropped = 0;  // oldest messages dropped from its full queue
  std::size_t queued = 0;     // waiting now
};

class WebServer {
 public:
  // Binds and listens at once (throws WebServerError naming the address and port); accepts once start() ran.
  WebServer(boost::asio::io_context& context, WebServerOptions options);
  ~WebServer();
  WebServer(const WebServer&) = delete;
  WebServer& operator=(const WebServer&) = delete;

  // Accepts from now on. `on_open(id)` is called, on a browser's own strand, for every new WebSocket browser
  // (to send it the current state with send_to); it must only post its work.
  void start(std::function<void(std::uint64_t id)> on_open);
  // Closes the acceptor and every connection; safe from any thread.
  void stop();

  std::uint16_t port() const { return port_; }
  const WebServerOptions& options() const { return options_; }

  // Queues `text` for every connected browser; safe from any thread, never blocks on a browser.
  void broadcast(std::string text);
  // Queues `text` for the browser `id` (if it is still there); safe from any thread.
  void send_to(std::uint64_t id, std::string text);
  // Every connected browser, and the drops of those already gone.
  std::vector<ClientStats> clients() const;
  std::uint64_t dropped_by_gone_clients() const { return dropped_by_gone_.load(); }

  class Session;  // one browser's WebSocket (web_server.cpp)

 private:
  void accept();
  void add(const std::shared_ptr<Session>& session);
  void remove(std::uint64_t id, std::uint64_t dropped);
  friend class Session;
  friend class HttpConnection;

  boost::asio::io_context& context_;
  WebServerOptions options_;
  boost::asio::ip::tcp::acceptor acceptor_;  // used on the io_context's threads by accept() and stop() only
  std::uint16_t port_ = 0;
  std::function<void(std::uint64_t)> on_open_;
  mutable std::mutex sessions_mutex_;  // clients() reads the table from other threads
  std::map<std::uint64_t, std::shared_ptr<Session>> sessions_;
  std::uint64_t next_id_ = 1;
  std::atomic<std::uint64_t> dropped_by_gone_{0};
  std::atomic<bool> stopped_{false};
};

}  // namespace rsms::view
