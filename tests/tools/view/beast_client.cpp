#include "tests/tools/view/beast_client.hpp"

#include <boost/asio/ip/tcp.hpp>
#include <boost/beast/http.hpp>

#include <stdexcept>

namespace rsms::test {

namespace asio = boost::asio;
namespace beast = boost::beast;
namespace http = beast::http;
using tcp = asio::ip::tcp;

HttpReply http_get(std::uint16_t port, const std::string& target) {
  asio::io_context context;
  beast::tcp_stream stream(context);
  stream.expires_after(std::chrono::seconds(10));
  stream.connect(tcp::endpoint(asio::ip::make_address("127.0.0.1"), port));
  http::request<http::empty_body> request(http::verb::get, target, 11);
  request.set(http::field::host, "127.0.0.1:" + std::to_string(port));
  http::write(stream, request);
  beast::flat_buffer buffer;
  http::response<http::string_body> response;
  http::read(stream, buffer, response);
  beast::error_code ignored;
  stream.socket().shutdown(tcp::socket::shutdown_both, ignored);
  return {static_cast<int>(response.result_int()), std::string(response[http::field::content_type]),
          std::move(response.body())};
}

WebSocketClient::WebSocketClient(std::uint16_t port, const std::string& target, int receive_buffer) : ws_(context_) {
  auto& socket = beast::get_lowest_layer(ws_).socket();
  socket.open(tcp::v4());
  if (receive_buffer > 0) socket.set_option(asio::socket_base::receive_buffer_size(receive_buffer));
  socket.connect(tcp::endpoint(asio::ip::make_address("127.0.0.1"), port));
  ws_.handshake("127.0.0.1:" + std::to_string(port), target);
  open_ = true;
}

WebSocketClient::~WebSocketClient() {
  if (!open_) return;
  beast::error_code ignored;
  beast::get_lowest_layer(ws_).socket().close(ignored);
}

std::optional<std::string> WebSocketClient::read(std::chrono::milliseconds timeout) {
  if (!open_) return std::nullopt;
  buffer_.clear();
  bool done = false;
  beast::error_code result;
  ws_.async_read(buffer_, [&](beast::error_code ec, std::size_t) {
    done = true;
    result = ec;
  });
  context_.restart();
  context_.run_for(timeout);
  if (!done) {
    // Timed out: closing the socket ends the read; the client is no longer usable.
    beast::error_code ignored;
    beast::get_lowest_layer(ws_).socket().close(ignored);
    context_.restart();
    context_.run();
    open_ = false;
    return std::nullopt;
  }
  if (result) {
    open_ = false;
    return std::nullopt;
  }
  return beast::buffers_to_string(buffer_.data());
}

void WebSocketClient::write(const std::string& text) {
  ws_.text(true);
  ws_.write(asio::buffer(text));
}

}  // namespace rsms::test
