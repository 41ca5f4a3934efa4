// `dyson view`'s server (cli/view/http_server), in process on a port of its own: it answers
// while another client holds a half-sent request open, drops that client after the request
// timeout, serves the page and the recording as they are, and closes connections beyond its
// limit at once.
#include "cli/view/http_server.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <sys/time.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>

namespace dyson::cli::view {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
using std::chrono::milliseconds;

// A blocking TCP client of 127.0.0.1 whose reads give up after `limit` (so that a server that
// never answers fails the test instead of hanging it).
class Client {
 public:
  Client(unsigned short port, milliseconds limit) : fd_(::socket(AF_INET, SOCK_STREAM, 0)) {
    timeval timeout{};
    timeout.tv_sec = static_cast<time_t>(limit.count() / 1000);
    timeout.tv_usec = static_cast<suseconds_t>(limit.count() % 1000 * 1000);
    ::setsockopt(fd_, SOL_SOCKET, SO_RCVTIMEO, &timeout, sizeof timeout);
    sockaddr_in address{};
    address.sin_family = AF_INET;
    address.sin_port = htons(port);
    address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    connected_ = ::connect(fd_, reinterpret_cast<const sockaddr*>(&address), sizeof address) == 0;
  }
  ~Client() { ::close(fd_); }
  Client(const Client&) = delete;
  Client& operator=(const Client&) = delete;

  bool connected() const { return connected_; }
  void send(const std::string& text) {
    ASSERT_EQ(::send(fd_, text.data(), text.size(), MSG_NOSIGNAL),
              static_cast<ssize_t>(text.size()));
  }
  // Everything until the server closes the connection; `closed` is false if the read limit
  // passed first.
  std::string read_all(bool& closed) {
    std::string out;
    char chunk[4096];
    while (true) {
      const ssize_t n = ::recv(fd_, chunk, sizeof chunk, 0);
      if (n > 0) {
        out.append(chunk, static_cast<std::size_t>(n));
        continue;
      }
      closed = n == 0 || errno == ECONNRESET;
      return out;
    }
  }

 private:
  int fd_;
  bool connected_ = false;
};

// A server on a free port, run on a thread of its own for the test's length.
class RunningServer {
 public:
  RunningServer(const fs::path& recording, ServerOptions options)
      : server_({"<html>the viewer</html>", "console.log('viewer');", "body {}"}, recording, 0,
                options),
        thread_([this] { server_.run(); }) {}
  ~RunningServer() {
    server_.stop();
    thread_.join();
  }
  RunningServer(const RunningServer&) = delete;
  RunningServer& operator=(const RunningServer&) = delete;

  unsigned short port() const { return server_.port(); }

 private:
  ViewerServer server_;
  std::thread thread_;
};

fs::path write_recording(const std::string& name, const std::string& bytes) {
  const fs::path dir = fs::path(DYSON_TEST_WORK_DIR) / "http_server";
  fs::create_directories(dir);
  std::ofstream(dir / name, std::ios::binary) << bytes;
  return dir / name;
}

std::string get(const std::string& target) {
  return "GET " + target + " HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n";
}

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

TEST(ViewerServer, AnswersWhileAnotherClientStallsAndDropsTheStalledOne) {
  constexpr double kTimeout = 2.0;  // s
  const fs::path recording = write_recording("stall.dysonrec", std::string("DYSONREC\0\1", 10));
  ServerOptions options;
  options.request_timeout = milliseconds(static_cast<int>(kTimeout * 1000));
  RunningServer server(recording, options);

  const auto start = Clock::now();
  Client stalled(server.port(), milliseconds(10000));
  ASSERT_TRUE(stalled.connected());
  stalled.send("GET / HTTP/1.1\r\nHost: 127.0.0.1\r\n");  // no blank line: half a request

  // Two more clients, the page and the recording, answered at once (well inside the timeout
  // the stalled client still has).
  for (const char* target : {"/", "/recording.dysonrec"}) {
    Client client(server.port(), milliseconds(10000));
    ASSERT_TRUE(client.connected());
    const auto asked = Clock::now();
    client.send(get(target));
    bool closed = false;
    const std::string answer = client.read_all(closed);
    EXPECT_TRUE(closed) << target;
    EXPECT_LT(seconds_since(asked), kTimeout / 2) << target;
    EXPECT_EQ(answer.rfind("HTTP/1.1 200 OK\r\n", 0), 0u) << answer;
    const std::string body = answer.substr(answer.find("\r\n\r\n") + 4);
    EXPECT_EQ(body, target == std::string("/") ? "<html>the viewer</html>"
                                               : std::string("DYSONREC\0\1", 10));
  }
  EXPECT_LT(seconds_since(start), kTimeout / 2);

  // The stalled client gets no answer, and is closed by the server once its time is up.
  bool closed = false;
  const std::string nothing = stalled.read_all(closed);
  const double waited = seconds_since(start);
  EXPECT_TRUE(closed);
  EXPECT_EQ(nothing, "");
  EXPECT_GE(waited, kTimeout - 0.1);
  EXPECT_LT(waited, kTimeout + 2.0);
}

// Connections beyond max_clients are closed at once; one slot freed serves again.
TEST(ViewerServer, ClosesConnectionsBeyondItsLimit) {
  const fs::path recording = write_recording("limit.dysonrec", "DYSONREC");
  ServerOptions options;
  options.request_timeout = milliseconds(1500);
  options.max_clients = 2;
  RunningServer server(recording, options);
  Client first(server.port(), milliseconds(5000));
  Client second(server.port(), milliseconds(5000));
  first.send("GET");
  second.send("GET");
  // Give the server the time to take both before the third comes.
  std::this_thread::sleep_for(milliseconds(200));
  Client third(server.port(), milliseconds(5000));
  const auto start = Clock::now();
  third.send(get("/"));
  bool closed = false;
  EXPECT_EQ(third.read_all(closed), "");
  EXPECT_TRUE(closed);
  EXPECT_LT(seconds_since(start), 1.0);
  // Once the first two are dropped (the request timeout), a new client is served.
  bool first_closed = false;
  first.read_all(first_closed);
  EXPECT_TRUE(first_closed);
  bool second_closed = false;
  second.read_all(second_closed);
  EXPECT_TRUE(second_closed);
  Client fourth(server.port(), milliseconds(5000));
  fourth.send(get("/viewer.js"));
  const std::string answer = fourth.read_all(closed);
  EXPECT_NE(answer.find("console.log('viewer');"), std::string::npos) << answer;
}

}  // namespace
}  // namespace dyson::cli::view
