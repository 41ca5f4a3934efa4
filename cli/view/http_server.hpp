// `dyson view`'s web server: the viewer's page and one recording, on 127.0.0.1 only (a
// recording may be private; nothing is served to the network). Boost.Beast, synchronous: one
// viewer at a time is what a local tool needs. The recording is read afresh at every request, so
// reloading the page shows a recording that is still being written up to its newest frame.
#pragma once

#include <filesystem>
#include <functional>

#include "cli/view/viewer_page.hpp"

namespace dyson::cli::view {

// Serves until the process is stopped. `listening` is called once with the bound port (the one
// asked for, or the one the system chose for port 0). Throws ViewError when the port cannot be
// bound.
void serve_viewer(const ViewerPage& page, const std::filesystem::path& recording,
                  unsigned short port, const std::function<void(unsigned short)>& listening);

}  // namespace dyson::cli::view
