#include "cli/view/http_server.hpp"

#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/steady_timer.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <fstream>
#include <memory>
#include <sstream>

#include "cli/view/view_error.hpp"

namespace dyson::cli::view {
namespace {

namespace asio = boost::asio;
namespace beast = boost::beast;
namespace http = beast::http;
using tcp = asio::ip::tcp;

struct Reply {
  http::status status = http::status::ok;
  std::string type;
  std::string body;
};

Reply route(std::string_view target, const ViewerPage& page,
            const std::filesystem::path& recording) {
  target = target.substr(0, target.find('?'));
  if (target == "/" || target == "/index.html") {
    return {http::status::ok, "text/html; charset=utf-8", page.index_html};
  }
  if (target == "/viewer.js") return {http::status::ok, "text/javascript", page.viewer_js};
  if (target == "/viewer.css") return {http::status::ok, "text/css", page.viewer_css};
  if (target == "/recording.dysonrec") {
    std::ifstream in(recording, std::ios::binary);
    if (!in) return {http::status::not_found, "text/plain", "the recording cannot be read\n"};
    std::ostringstream bytes;
    bytes << in.rdbuf();
    return {http::status::ok, "application/octet-stream", std::move(bytes).str()};
  }
  return {http::status::not_found, "text/plain", "not found\n"};
}

// What the server shares with its connections. It outlives them: the io_context that holds
// their handlers is destroyed first (ViewerServer::State declares it after this).
struct Shared {
  ViewerPage page;
  std::filesystem::path recording;
  ServerOptions options;
  std::size_t clients = 0;  // connections open (one thread: no lock)
};

// One connection: read a request (within request_timeout), answer it (within
// response_timeout), close. Kept alive by the handler it waits in.
class Connection : public std::enable_shared_from_this<Connection> {
 public:
  Connection(tcp::socket socket, Shared& shared) : stream_(std::move(socket)), shared_(shared) {
    ++shared_.clients;
  }
  ~Connection() { --shared_.clients; }
  Connection(const Connection&) = delete;
  Connection& operator=(const Connection&) = delete;

  void start() {
    parser_.header_limit(64 * 1024);
    // On expiry the stream closes the socket and the read ends with beast::error::timeout.
    stream_.expires_after(shared_.options.request_timeout);
    http::async_read(
        stream_, buffer_, parser_,
        [self = shared_from_this()](beast::error_code error, std::size_t) { self->answer(error); });
  }

 private:
  void answer(beast::error_code error) {
    if (error) return;  // gone, garbage or too slow: nothing to answer, the socket closes
    const auto& request = parser_.get();
    Reply reply;
    if (request.method() != http::verb::get && request.method() != http::verb::head) {
      reply = {http::status::method_not_allowed, "text/plain", "GET only\n"};
    } else {
      const auto target = request.target();
      reply =
          route(std::string_view(target.data(), target.size()), shared_.page, shared_.recording);
    }
    response_.result(reply.status);
    response_.version(request.version());
    response_.set(http::field::server, "dyson view");
    response_.set(http::field::content_type, reply.type);
    response_.set(http::field::cache_control, "no-store");
    response_.keep_alive(false);
    if (request.method() != http::verb::head) response_.body() = std::move(reply.body);
    response_.prepare_payload();
    stream_.expires_after(shared_.options.response_timeout);
    http::async_write(stream_, response_,
                      [self = shared_from_this()](beast::error_code, std::size_t) {
                        beast::error_code ignored;
                        self->stream_.socket().shutdown(tcp::socket::shutdown_both, ignored);
                      });
  }

  beast::tcp_stream stream_;
  Shared& shared_;
  beast::flat_buffer buffer_;
  http::request_parser<http::empty_body> parser_;
  http::response<http::string_body> response_;
};

}  // namespace

struct ViewerServer::State {
  Shared shared;
  asio::io_context context{1};
  tcp::acceptor acceptor{context};
  asio::steady_timer retry{context};

  void accept() {
    acceptor.async_accept([this](beast::error_code error, tcp::socket socket) {
      if (error == asio::error::operation_aborted) return;
      if (error) {
        // Out of file descriptors, say: try again shortly rather than spin.
        retry.expires_after(std::chrono::milliseconds(50));
        retry.async_wait([this](beast::error_code e) {
          if (!e) accept();
        });
        return;
      }
      if (shared.clients < shared.options.max_clients) {
        std::make_shared<Connection>(std::move(socket), shared)->start();
      }  // else the socket closes here
      accept();
    });
  }
};

ViewerServer::ViewerServer(ViewerPage page, std::filesystem::path recording, unsigned short port,
                           ServerOptions options)
    : state_(std::make_unique<State>()) {
  state_->shared = {std::move(page), std::move(recording), options, 0};
  tcp::acceptor& acceptor = state_->acceptor;
  beast::error_code error;
  const tcp::endpoint endpoint(asio::ip::make_address_v4("127.0.0.1"), port);
  acceptor.open(endpoint.protocol(), error);
  if (!error) acceptor.set_option(asio::socket_base::reuse_address(true), error);
  if (!error) acceptor.bind(endpoint, error);
  if (!error) acceptor.listen(asio::socket_base::max_listen_connections, error);
  if (error) {
    throw ViewError("cannot listen on 127.0.0.1:" + std::to_string(port) + ": " + error.message() +
                    " (choose another --port)");
  }
  state_->accept();
}

ViewerServer::~ViewerServer() = default;

unsigned short ViewerServer::port() const {
  return state_->acceptor.local_endpoint().port();
}

void ViewerServer::run() {
  state_->context.run();
}

void ViewerServer::stop() {
  state_->context.stop();
}

void serve_viewer(const ViewerPage& page, const std::filesystem::path& recording,
                  unsigned short port, const std::function<void(unsigned short)>& listening) {
  ViewerServer server(page, recording, port);
  listening(server.port());
  server.run();
}

}  // namespace dyson::cli::view
