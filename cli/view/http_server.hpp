// `dyson view`'s web server: the viewer's page and one recording, on 127.0.0.1 only (a
// recording may be private; nothing is served to the network). Boost.Beast's asynchronous API on
// one thread: every client is served at once, interleaved (a browser opens several connections,
// and a second tab or `curl` must not wait for the first), and a client that connects but does
// not finish its request within a timeout is dropped, so that it holds up no one and nothing
// stays open for ever. The recording is read afresh at every request, so reloading the page
// shows a recording that is still being written up to its newest frame.
#pragma once

#include <chrono>
#include <cstddef>
#include <filesystem>
#include <functional>
#include <memory>

#include "cli/view/viewer_page.hpp"

namespace dyson::cli::view {

struct ServerOptions {
  // From the connection to the request's last byte; then the server closes the connection.
  std::chrono::milliseconds request_timeout{5000};
  // To write an answer (the recording may be hundreds of megabytes; loopback is fast): a
  // client that stops reading is dropped after this.
  std::chrono::milliseconds response_timeout{60000};
  // Connections served at once; one more is closed at once (a browser opens about six).
  std::size_t max_clients = 64;
};

class ViewerServer {
 public:
  // Listens on 127.0.0.1:`port` (0: a port the system chooses). Throws ViewError when the port
  // cannot be bound.
  ViewerServer(ViewerPage page, std::filesystem::path recording, unsigned short port,
               ServerOptions options = {});
  ~ViewerServer();
  ViewerServer(const ViewerServer&) = delete;
  ViewerServer& operator=(const ViewerServer&) = delete;

  // The bound port.
  unsigned short port() const;
  // Serves every client on the calling thread until stop().
  void run();
  // From any thread: run() returns soon after, dropping the connections still open.
  void stop();

 private:
  struct State;
  std::unique_ptr<State> state_;
};

// Serves until the process is stopped. `listening` is called once with the bound port (the one
// asked for, or the one the system chose for port 0). Throws ViewError when the port cannot be
// bound.
void serve_viewer(const ViewerPage& page, const std::filesystem::path& recording,
                  unsigned short port, const std::function<void(unsigned short)>& listening);

}  // namespace dyson::cli::view
