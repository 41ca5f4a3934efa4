// `dyson view` and `dyson movie` as a user runs them, on a recording of the example pendulum:
// the served page and recording, the movie's frame count and duration (ffprobe), frames that
// change while the pendulum swings, and a still.
#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "tests/support/dyson_run.hpp"

namespace dyson::cli::view {
namespace {

namespace fs = std::filesystem;
using test_support::read_text;
using test_support::shell_quote;
using test_support::WorkDirectory;

// Runs a shell command; its standard output.
std::string output_of(const std::string& command) {
  std::string text;
  FILE* pipe = ::popen(command.c_str(), "r");
  if (pipe == nullptr) return text;
  char buffer[4096];
  while (std::size_t got = std::fread(buffer, 1, sizeof buffer, pipe)) text.append(buffer, got);
  ::pclose(pipe);
  return text;
}

std::string dyson() {
  return shell_quote(DYSON_EXECUTABLE);
}

// Two seconds of the example pendulum swinging, recorded at 60 Hz.
fs::path record_pendulum(WorkDirectory& work) {
  const fs::path recording = work.file("pendulum.dysonrec");
  const auto run = work.run("examples/pendulum/pendulum.dnd",
                            {"--until", "2", "--quiet", "--record", recording.string()});
  EXPECT_EQ(run.exit_code, 0) << run.stderr_text;
  return recording;
}

// The movie has the frames asked for (1 s at 20 fps from t = 0.5: 21 frames, the end included),
// lasts their number over the rate, and its frames change from one to the next as the pendulum
// swings.
TEST(Movie, FramesAndDurationAreTheRequestedOnesAndTheyChange) {
  WorkDirectory work;
  const fs::path recording = record_pendulum(work);
  const fs::path movie = work.file("swing.mp4");
  const std::string command = dyson() + " movie " + shell_quote(recording.string()) + " -o " +
                              shell_quote(movie.string()) +
                              " --from 0.5 --to 1.5 --fps 20 --size 320x240 --camera fixed";
  ASSERT_EQ(std::system(command.c_str()), 0) << command;
  const std::string probe = output_of(
      "ffprobe -v error -count_frames -select_streams v:0 -show_entries "
      "stream=nb_read_frames,width,height:format=duration -of default=noprint_wrappers=1 " +
      shell_quote(movie.string()));
  EXPECT_NE(probe.find("nb_read_frames=21"), std::string::npos) << probe;
  EXPECT_NE(probe.find("width=320"), std::string::npos) << probe;
  EXPECT_NE(probe.find("height=240"), std::string::npos) << probe;
  const std::size_t at = probe.find("duration=");
  ASSERT_NE(at, std::string::npos) << probe;
  EXPECT_NEAR(std::stod(probe.substr(at + 9)), 21.0 / 20.0, 0.06) << probe;

  // Grey frames, 320 x 240 bytes each, decoded by ffmpeg: each differs from the one before.
  const std::string gray = output_of("ffmpeg -v error -i " + shell_quote(movie.string()) +
                                     " -f rawvideo -pix_fmt gray -");
  const std::size_t frame = 320 * 240;
  ASSERT_EQ(gray.size(), 21 * frame);
  for (std::size_t k = 1; k < 21; ++k) {
    std::size_t changed = 0;
    for (std::size_t i = 0; i < frame; ++i) {
      const int d = static_cast<unsigned char>(gray[k * frame + i]) -
                    static_cast<unsigned char>(gray[(k - 1) * frame + i]);
      changed += d > 8 || d < -8;
    }
    EXPECT_GT(changed, 20u) << "frames " << k - 1 << " and " << k << " are the same";
  }
}

// A still is a PNG of the requested size; a time outside the run is refused with a message.
TEST(Movie, StillsAndTheirLimits) {
  WorkDirectory work;
  const fs::path recording = record_pendulum(work);
  const fs::path still = work.file("still.png");
  ASSERT_EQ(std::system((dyson() + " movie " + shell_quote(recording.string()) + " -o " +
                         shell_quote(still.string()) + " --png 1 --size 400x300")
                            .c_str()),
            0);
  const std::string png = read_text(still);
  ASSERT_GT(png.size(), 24u);
  EXPECT_EQ(png.substr(1, 3), "PNG");
  // Width and height, big-endian, at bytes 16 and 20 of the IHDR chunk.
  const auto be32 = [&](std::size_t at) {
    return static_cast<unsigned char>(png[at]) << 24 |
           static_cast<unsigned char>(png[at + 1]) << 16 |
           static_cast<unsigned char>(png[at + 2]) << 8 | static_cast<unsigned char>(png[at + 3]);
  };
  EXPECT_EQ(be32(16), 400);
  EXPECT_EQ(be32(20), 300);
  const std::string refused = output_of(dyson() + " movie " + shell_quote(recording.string()) +
                                        " -o /dev/null --png 7 2>&1");
  EXPECT_NE(refused.find("error: --from 7 --to 7: iteration 1 lasts from 0 to 2 s"),
            std::string::npos)
      << refused;
}

// Out-takes: the last half second of each chosen iteration of a training recording, one after
// the other (3 iterations of 1 s; iterations 1 and 3 at 10 fps: 6 frames each).
TEST(Movie, OuttakesAreTheLastSecondsOfEachIteration) {
  WorkDirectory work;
  const fs::path recording = work.file("training.dysonrec");
  const auto run = work.run(
      "examples/pendulum/pendulum.dnd",
      {"--iterations", "3", "--iteration-time", "1", "--quiet", "--record", recording.string()});
  ASSERT_EQ(run.exit_code, 0) << run.stderr_text;
  const fs::path movie = work.file("outtakes.mp4");
  const std::string command = dyson() + " movie " + shell_quote(recording.string()) + " -o " +
                              shell_quote(movie.string()) +
                              " --outtakes 1,3 --outtake-seconds 0.5 --fps 10 --size 160x120";
  ASSERT_EQ(std::system(command.c_str()), 0) << command;
  const std::string probe = output_of(
      "ffprobe -v error -count_frames -select_streams v:0 -show_entries stream=nb_read_frames "
      "-of default=noprint_wrappers=1 " +
      shell_quote(movie.string()));
  EXPECT_NE(probe.find("nb_read_frames=12"), std::string::npos) << probe;
  const std::string refused = output_of(dyson() + " movie " + shell_quote(recording.string()) +
                                        " -o /dev/null --outtakes 4 2>&1");
  EXPECT_NE(refused.find("error: the recording has no iteration 4 (it has 1 to 3)"),
            std::string::npos)
      << refused;
}

// One HTTP GET on 127.0.0.1; the whole response.
std::string http_get(int port, const std::string& target) {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_port = htons(static_cast<std::uint16_t>(port));
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (::connect(fd, reinterpret_cast<sockaddr*>(&address), sizeof address) != 0) {
    ::close(fd);
    return "";
  }
  const std::string request = "GET " + target + " HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n";
  static_cast<void>(::write(fd, request.data(), request.size()));
  std::string response;
  char buffer[65536];
  for (ssize_t got; (got = ::read(fd, buffer, sizeof buffer)) > 0;) response.append(buffer, got);
  ::close(fd);
  return response;
}

// `dyson view` prints its URL and serves the page and the very bytes of the recording there.
TEST(View, ServesThePageAndTheRecording) {
  WorkDirectory work;
  const fs::path recording = record_pendulum(work);
  const fs::path log = work.file("view.log");
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    const int out = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    ::dup2(out, 1);
    ::execl(DYSON_EXECUTABLE, DYSON_EXECUTABLE, "view", recording.c_str(), "--port", "0",
            static_cast<char*>(nullptr));
    ::_exit(127);
  }
  int port = 0;
  for (int attempt = 0; attempt < 100 && port == 0; ++attempt) {
    ::usleep(50'000);
    const std::string text = read_text(log);
    const std::size_t at = text.find("http://127.0.0.1:");
    if (at != std::string::npos && text.find('/', at + 17) != std::string::npos) {
      port = std::stoi(text.substr(at + 17));
    }
  }
  ASSERT_GT(port, 0) << read_text(log);
  const std::string page = http_get(port, "/");
  EXPECT_NE(page.find("200 OK"), std::string::npos);
  EXPECT_NE(page.find("viewer.js"), std::string::npos);
  const std::string file = http_get(port, "/recording.dysonrec");
  const std::string bytes = read_text(recording);
  EXPECT_EQ(file.substr(file.size() - bytes.size()), bytes);
  EXPECT_NE(http_get(port, "/../../etc/passwd").find("404"), std::string::npos);
  ::kill(pid, SIGTERM);
  ::waitpid(pid, nullptr, 0);
}

}  // namespace
}  // namespace dyson::cli::view
