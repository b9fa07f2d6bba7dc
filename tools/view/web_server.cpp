#include "tools/view/web_server.hpp"

#include <boost/asio/post.hpp>
#include <boost/asio/strand.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>

#include <fstream>
#include <optional>
#include <sstream>
#include <utility>

#include "tools/view/client_queue.hpp"
#include "tools/view/web_assets.hpp"

namespace rsms::view {

namespace asio = boost::asio;
namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
using tcp = asio::ip::tcp;

namespace {

std::string content_type_of(const std::string& name) {
  if (name.ends_with(".html")) return "text/html; charset=utf-8";
  if (name.ends_with(".js")) return "application/javascript; charset=utf-8";
  if (name.ends_with(".css")) return "text/css; charset=utf-8";
  if (name.ends_with(".map")) return "application/json";
  return "application/octet-stream";
}

std::optional<std::string> read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::nullopt;
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// What a GET of `target` serves: the body and its content type, or nothing (404). Only the page's three files
// (embedded, or from --web-dir) and plain file names in the dygraphs folder: no path from a request ever reaches
// another folder.
struct Served {
  std::string body;
  std::string content_type;
};
std::optional<Served> serve(const WebServerOptions& o, std::string target) {
  if (const auto q = target.find('?'); q != std::string::npos) target.resize(q);
  if (target == "/") target = "/index.html";
  if (target == "/index.html" || target == "/view.js" || target == "/view.css") {
    const std::string name = target.substr(1);
    if (!o.web_dir.empty()) {
      auto body = read_file(o.web_dir + "/" + name);
      if (!body) return std::nullopt;
      return Served{std::move(*body), content_type_of(name)};
    }
    for (const WebAsset& asset : web_assets()) {
      if (asset.name == name) return Served{std::string(asset.content), content_type_of(name)};
    }
    return std::nullopt;
  }
  constexpr std::string_view kDygraphs = "/dygraphs/";
  if (target.starts_with(kDygraphs)) {
    const std::string name = target.substr(kDygraphs.size());
    const bool plain = !name.empty() && name.front() != '.' &&
                       name.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789._-") ==
                           std::string::npos;
    if (!plain) return std::nullopt;
    auto body = read_file(o.dygraphs_dir + "/" + name);
    if (!body) return std::nullopt;
    return Served{std::move(*body), content_type_of(name)};
  }
  return std::nullopt;
}

}  // namespace

// One browser's WebSocket. Everything it does runs on its own strand (the stream's executor).
class WebServer::Session : public std::enable_shared_from_this<WebServer::Session> {
 public:
  Session(WebServer& server, std::uint64_t id, tcp::socket&& socket)
      : server_(server), id_(id), ws_(std::move(socket)), queue_(server.options_.client_queue) {
    boost::system::error_code ec;
    peer_ = beast::get_lowest_layer(ws_).socket().remote_endpoint(ec).address().to_string() + ":" +
            std::to_string(beast::get_lowest_layer(ws_).socket().remote_endpoint(ec).port());
  }

  void accept(http::request<http::string_body> request) {
    beast::get_lowest_layer(ws_).expires_never();  // the WebSocket's own timeouts from here on
    // Suggested server timeouts: a browser gone without a FIN is closed after the idle timeout, freeing its queue.
    ws_.set_option(websocket::stream_base::timeout::suggested(beast::role_type::server));
    ws_.text(true);
    ws_.async_accept(request, [self = shared_from_this()](beast::error_code ec) {
      if (ec) return self->close(ec);
      self->server_.add(self);
      if (self->server_.on_open_) self->server_.on_open_(self->id_);
      self->read();
    });
  }

  // From any thread: the message goes to this browser's strand and queue.
  void post(ClientQueue::Message message) {
    asio::post(ws_.get_executor(), [self = shared_from_this(), m = std::move(message)]() mutable {
      if (self->closed_) return;
      self->queue_.push(std::move(m));
      self->dropped_ = self->queue_.dropped();
      self->queued_ = self->queue_.size();
      if (!self->writing_) self->write_next();
    });
  }
  void shutdown() {
    asio::post(ws_.get_executor(), [self = shared_from_this()] {
      if (self->closed_) return;
      beast::error_code ignored;
      beast::get_lowest_layer(self->ws_).socket().close(ignored);
    });
  }

  ClientStats stats() const { return {id_, peer_, sent_.load(), dropped_.load(), queued_.load()}; }
  std::uint64_t id() const { return id_; }

 private:
  // The page sends nothing the server needs; reading keeps control frames (ping, close) flowing.
  void read() {
    ws_.async_read(in_, [self = shared_from_this()](beast::error_code ec, std::size_t) {
      if (ec) return self->close(ec);
      self->in_.consume(self->in_.size());
      self->read();
    });
  }
  void write_next() {
    in_flight_ = queue_.pop();
    queued_ = queue_.size();
    if (!in_flight_) {
      writing_ = false;
      return;
    }
    writing_ = true;
    ws_.async_write(asio::buffer(*in_flight_), [self = shared_from_this()](beast::error_code ec, std::size_t) {
      if (ec) return self->close(ec);
      ++self->sent_;
      self->write_next();
    });
  }
  void close(beast::error_code) {
    if (closed_) return;
    closed_ = true;
    server_.remove(id_, queue_.dropped());
  }

  WebServer& server_;
  std::uint64_t id_;
  std::string peer_;
  websocket::stream<beast::tcp_stream> ws_;
  beast::flat_buffer in_;
  ClientQueue queue_;
  ClientQueue::Message in_flight_;
  bool writing_ = false;
  bool closed_ = false;
  std::atomic<std::uint64_t> sent_{0}, dropped_{0};
  std::atomic<std::size_t> queued_{0};
};

// One HTTP connection: static files until it asks for the WebSocket, which then takes the socket over.
class HttpConnection : public std::enable_shared_from_this<HttpConnection> {
 public:
  HttpConnection(WebServer& server, tcp::socket&& socket) : server_(server), stream_(std::move(socket)) {}

  void read() {
    request_ = {};
    stream_.expires_after(std::chrono::seconds(30));
    http::async_read(stream_, buffer_, request_, [self = shared_from_this()](beast::error_code ec, std::size_t) {
      if (ec) return;  // closed, timed out or not HTTP: the connection just ends
      self->handle();
    });
  }

 private:
  void handle() {
    if (websocket::is_upgrade(request_)) {
      if (request_.target() != "/ws") return respond(http::status::not_found, "text/plain", "no WebSocket here\n");
      std::uint64_t id = 0;
      {
        const std::lock_guard lock(server_.sessions_mutex_);
        id = server_.next_id_++;
      }
      std::make_shared<WebServer::Session>(server_, id, stream_.release_socket())->accept(std::move(request_));
      return;
    }
    if (request_.method() != http::verb::get && request_.method() != http::verb::head) {
      return respond(http::status::method_not_allowed, "text/plain", "GET only\n");
    }
    if (request_.target() == "/favicon.ico") return respond(http::status::no_content, "text/plain", "");
    auto served = serve(server_.options_, std::string(request_.target()));
    if (!served) {
      return respond(http::status::not_found, "text/plain", "not found: " + std::string(request_.target()) + "\n");
    }
    respond(http::status::ok, served->content_type, std::move(served->body));
  }

  void respond(http::status status, const std::string& type, std::string body) {
    auto response = std::make_shared<http::response<http::string_body>>(status, request_.version());
    response->set(http::field::server, "rsms view");
    response->set(http::field::content_type, type);
    response->set(http::field::cache_control, "no-store");
    response->keep_alive(request_.keep_alive());
    if (request_.method() != http::verb::head) response->body() = std::move(body);
    response->prepare_payload();
    http::async_write(stream_, *response, [self = shared_from_this(), response](beast::error_code ec, std::size_t) {
      if (ec || !response->keep_alive()) {
        beast::error_code ignored;
        self->stream_.socket().shutdown(tcp::socket::shutdown_send, ignored);
        return;
      }
      self->read();
    });
  }

  WebServer& server_;
  beast::tcp_stream stream_;
  beast::flat_buffer buffer_;
  http::request<http::string_body> request_;
};

WebServer::WebServer(asio::io_context& context, WebServerOptions options)
    : context_(context), options_(std::move(options)), acceptor_(asio::make_strand(context)) {
  boost::system::error_code ec;
  const auto address = asio::ip::make_address(options_.bind_address, ec);
  const std::string where = options_.bind_address + ":" + std::to_string(options_.port);
  if (ec) throw WebServerError("--bind " + options_.bind_address + " is not an IP address (" + ec.message() + ")");
  const tcp::endpoint endpoint(address, options_.port);
  acceptor_.open(endpoint.protocol(), ec);
  if (!ec) acceptor_.set_option(asio::socket_base::reuse_address(true), ec);
  if (!ec) acceptor_.bind(endpoint, ec);
  if (!ec) acceptor_.listen(asio::socket_base::max_listen_connections, ec);
  if (ec) throw WebServerError("cannot listen on " + where + ": " + ec.message());
  port_ = acceptor_.local_endpoint().port();
}

WebServer::~WebServer() { stop(); }

void WebServer::start(std::function<void(std::uint64_t)> on_open) {
  on_open_ = std::move(on_open);
  asio::post(acceptor_.get_executor(), [this] { accept(); });
}

void WebServer::accept() {
  acceptor_.async_accept(asio::make_strand(context_), [this](boost::system::error_code ec, tcp::socket socket) {
    if (ec == asio::error::operation_aborted || stopped_) return;
    if (!ec) {
      boost::system::error_code ignored;
      // A small kernel buffer per browser: a reader that stalls fills it quickly and then only its queue.
      socket.set_option(asio::socket_base::send_buffer_size(options_.socket_send_buffer), ignored);
      socket.set_option(tcp::no_delay(true), ignored);
      std::make_shared<HttpConnection>(*this, std::move(socket))->read();
    }
    accept();
  });
}

void WebServer::stop() {
  if (stopped_.exchange(true)) return;
  boost::system::error_code ignored;
  // From any thread: the acceptor is closed on its strand; if the context no longer runs, the close happens here.
  if (context_.stopped()) {
    acceptor_.close(ignored);
  } else {
    asio::post(acceptor_.get_executor(), [this] {
      boost::system::error_code e;
      acceptor_.close(e);
    });
  }
  std::map<std::uint64_t, std::shared_ptr<Session>> sessions;
  {
    const std::lock_guard lock(sessions_mutex_);
    sessions.swap(sessions_);
  }
  for (auto& [id, s] : sessions) s->shutdown();
}

void WebServer::add(const std::shared_ptr<Session>& session) {
  const std::lock_guard lock(sessions_mutex_);
  if (!stopped_) sessions_[session->id()] = session;
}

void WebServer::remove(std::uint64_t id, std::uint64_t dropped) {
  dropped_by_gone_ += dropped;
  const std::lock_guard lock(sessions_mutex_);
  sessions_.erase(id);
}

void WebServer::broadcast(std::string text) {
  const auto message = std::make_shared<const std::string>(std::move(text));
  const std::lock_guard lock(sessions_mutex_);
  for (auto& [id, s] : sessions_) s->post(message);
}

void WebServer::send_to(std::uint64_t id, std::string text) {
  const std::lock_guard lock(sessions_mutex_);
  if (const auto it = sessions_.find(id); it != sessions_.end()) {
    it->second->post(std::make_shared<const std::string>(std::move(text)));
  }
}

std::vector<ClientStats> WebServer::clients() const {
  std::vector<ClientStats> out;
  const std::lock_guard lock(sessions_mutex_);
  for (const auto& [id, s] : sessions_) out.push_back(s->stats());
  return out;
}

}  // namespace rsms::view
