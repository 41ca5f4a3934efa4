#include "cli/view/http_server.hpp"

#include <boost/asio/ip/tcp.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <fstream>
#include <iostream>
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

void answer(tcp::socket& socket, const ViewerPage& page, const std::filesystem::path& recording) {
  beast::flat_buffer buffer;
  http::request_parser<http::empty_body> parser;
  parser.header_limit(64 * 1024);
  beast::error_code error;
  http::read(socket, buffer, parser, error);
  if (error) return;  // a client that went away or sent garbage: nothing to answer
  const auto& request = parser.get();
  Reply reply;
  if (request.method() != http::verb::get && request.method() != http::verb::head) {
    reply = {http::status::method_not_allowed, "text/plain", "GET only\n"};
  } else {
    const auto target = request.target();
    reply = route(std::string_view(target.data(), target.size()), page, recording);
  }
  http::response<http::string_body> response(reply.status, request.version());
  response.set(http::field::server, "dyson view");
  response.set(http::field::content_type, reply.type);
  response.set(http::field::cache_control, "no-store");
  response.keep_alive(false);
  if (request.method() != http::verb::head) response.body() = std::move(reply.body);
  response.prepare_payload();
  http::write(socket, response, error);
  socket.shutdown(tcp::socket::shutdown_both, error);
}

}  // namespace

void serve_viewer(const ViewerPage& page, const std::filesystem::path& recording,
                  unsigned short port, const std::function<void(unsigned short)>& listening) {
  asio::io_context context;
  tcp::acceptor acceptor(context);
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
  listening(acceptor.local_endpoint().port());
  while (true) {
    tcp::socket socket(context);
    acceptor.accept(socket, error);
    if (error) continue;
    answer(socket, page, recording);
  }
}

}  // namespace dyson::cli::view
