#pragma once
// A small HTTP and WebSocket client on Boost.Beast for the live view's tests: a real client on a real socket
// (loopback), as a browser would connect, with bounded waits so that a test never hangs.
#include <boost/asio/io_context.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/websocket.hpp>

#include <chrono>
#include <cstdint>
#include <optional>
#include <string>

namespace rsms::test {

struct HttpReply {
  int status = 0;
  std::string content_type;
  std::string body;
};

// GET `target` from 127.0.0.1:`port` (HTTP/1.1, one request, 10 s at most).
HttpReply http_get(std::uint16_t port, const std::string& target);

class WebSocketClient {
 public:
  // Connects to ws://127.0.0.1:port/target. `receive_buffer` > 0 sets SO_RCVBUF before connecting (a client that
  // means never to read keeps the kernel's share small, so the server's side fills quickly).
  WebSocketClient(std::uint16_t port, const std::string& target, int receive_buffer = 0);
  ~WebSocketClient();
  WebSocketClient(const WebSocketClient&) = delete;
  WebSocketClient& operator=(const WebSocketClient&) = delete;

  // The next message, or nothing when none came within `timeout` (the connection is then closed) or it closed.
  std::optional<std::string> read(std::chrono::milliseconds timeout);
  void write(const std::string& text);
  bool open() const { return open_; }

 private:
  boost::asio::io_context context_;
  boost::beast::websocket::stream<boost::beast::tcp_stream> ws_;
  boost::beast::flat_buffer buffer_;
  bool open_ = false;
};

}  // namespace rsms::test
