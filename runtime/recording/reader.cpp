#include "runtime/recording/reader.hpp"

#include <fmt/format.h>
#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>

#include <nlohmann/json.hpp>

namespace dyson::runtime::recording {
namespace {

template <class T>
T get(const std::byte* at) {
  T value;
  std::memcpy(&value, at, sizeof value);
  return value;
}

std::vector<std::string> names(const nlohmann::json& list) {
  std::vector<std::string> out;
  for (const nlohmann::json& entry : list) out.push_back(entry.at("name").get<std::string>());
  return out;
}

}  // namespace

Recording Recording::read(const std::filesystem::path& path) {
  const auto fail = [&](const std::string& what) -> RecordingError {
    return RecordingError(fmt::format("{}: error: {}", path.string(), what));
  };
  // nlohmann converts a float to an integer by a cast, which is undefined beyond the integer's
  // range: a count must be written as a non-negative integer.
  const auto count = [&](const nlohmann::json& header, const char* key) {
    const nlohmann::json& value = header.at(key);
    if (!value.is_number_unsigned()) {
      throw fail(fmt::format("the recording header's '{}' is {}, not a non-negative integer", key,
                             value.dump().substr(0, 40)));
    }
    return value.get<std::size_t>();
  };
  std::ifstream in(path, std::ios::binary);
  if (!in) throw fail("cannot open the file");
  const std::string file((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto* bytes = reinterpret_cast<const std::byte*>(file.data());
  if (file.size() < kPreambleBytes || std::memcmp(file.data(), kMagic, sizeof kMagic) != 0) {
    throw fail("not a Dyson recording (no DYSONREC preamble)");
  }
  const auto version = get<std::uint32_t>(bytes + 8);
  if (version > kVersion) {
    throw fail(fmt::format(
        "recording version {} is newer than this Dyson reads (version {}); update Dyson", version,
        kVersion));
  }
  if (version == 0) throw fail("recording version 0 is not a valid version");
  const auto header_bytes = get<std::uint32_t>(bytes + 12);
  if (header_bytes > file.size() - kPreambleBytes) throw fail("the header is cut short");

  Recording r;
  r.header_json_ = file.substr(kPreambleBytes, header_bytes);
  try {
    const nlohmann::json header = nlohmann::json::parse(r.header_json_);
    r.system_ = header.at("system").get<std::string>();
    r.training_ = header.at("training").get<bool>();
    r.body_names_ = names(header.at("bodies"));
    r.signal_names_ = names(header.at("signals"));
    r.layout_.bodies = r.body_names_.size();
    r.layout_.contacts = header.at("contacts").size();
    r.layout_.positions = count(header, "nq");
    r.layout_.signals = r.signal_names_.size();
    // A frame is one record, whose length is a u32: a larger nq cannot be read, and would
    // overflow the offsets (the lists' lengths are bounded by the header's).
    constexpr std::size_t max_record = std::numeric_limits<std::uint32_t>::max();
    if (r.layout_.positions > max_record / 4) {
      throw fail(fmt::format("nq {}: more joint coordinates than a frame record holds",
                             r.layout_.positions));
    }
    const std::size_t frame_bytes = count(header, "frame_bytes");
    if (frame_bytes != r.layout_.frame_bytes()) {
      throw fail(fmt::format("frame_bytes {} disagrees with the header's lists ({} bytes)",
                             frame_bytes, r.layout_.frame_bytes()));
    }
  } catch (const nlohmann::json::exception& e) {
    throw fail(
        fmt::format("the header is not a version-{} recording header: {}", version, e.what()));
  }

  std::size_t at = kPreambleBytes + header_bytes;
  const std::size_t frame_bytes = r.layout_.frame_bytes();
  while (file.size() - at >= kRecordHeadBytes) {
    const auto tag = static_cast<RecordTag>(get<std::uint32_t>(bytes + at));
    const std::size_t length = get<std::uint32_t>(bytes + at + 4);
    if (length > file.size() - at - kRecordHeadBytes) break;  // cut short
    const std::byte* payload = bytes + at + kRecordHeadBytes;
    if (tag == RecordTag::frame) {
      if (length != frame_bytes) {
        throw fail(fmt::format("frame {} has {} bytes, the header says {}", r.num_frames_, length,
                               frame_bytes));
      }
      r.frames_.insert(r.frames_.end(), payload, payload + length);
      const std::uint32_t iteration = get<std::uint32_t>(payload + FrameLayout::iteration_offset);
      if (r.iterations_.empty() || r.iterations_.back().iteration != iteration) {
        r.iterations_.push_back({iteration, IterationEnd::time_limit, 0.0});
      }
      r.iterations_.back().duration = get<double>(payload);
      ++r.num_frames_;
    } else if (tag == RecordTag::iteration_end && length >= kIterationEndBytes) {
      const std::uint32_t iteration = get<std::uint32_t>(payload);
      if (r.iterations_.empty() || r.iterations_.back().iteration != iteration) {
        r.iterations_.push_back({iteration, IterationEnd::time_limit, 0.0});
      }
      r.iterations_.back().end = static_cast<IterationEnd>(get<std::uint32_t>(payload + 4));
      r.iterations_.back().duration = get<double>(payload + 8);
    }  // other tags: later additions, skipped
    at += kRecordHeadBytes + length;
  }
  r.truncated_bytes_ = file.size() - at;
  return r;
}

const std::byte* Recording::frame_data(std::size_t frame) const {
  if (frame >= num_frames_) throw std::out_of_range("recording frame index");
  return frames_.data() + frame * layout_.frame_bytes();
}

double Recording::time(std::size_t frame) const {
  return get<double>(frame_data(frame));
}

std::uint32_t Recording::iteration(std::size_t frame) const {
  return get<std::uint32_t>(frame_data(frame) + FrameLayout::iteration_offset);
}

std::array<float, kFloatsPerBody> Recording::body_pose(std::size_t frame, std::size_t body) const {
  if (body >= layout_.bodies) throw std::out_of_range("recording body index");
  return get<std::array<float, kFloatsPerBody>>(frame_data(frame) + FrameLayout::poses_offset +
                                                4 * kFloatsPerBody * body);
}

std::array<float, kFloatsPerContact> Recording::contact(std::size_t frame,
                                                        std::size_t point) const {
  if (point >= layout_.contacts) throw std::out_of_range("recording contact index");
  return get<std::array<float, kFloatsPerContact>>(frame_data(frame) + layout_.contacts_offset() +
                                                   4 * kFloatsPerContact * point);
}

float Recording::position(std::size_t frame, std::size_t k) const {
  if (k >= layout_.positions) throw std::out_of_range("recording position index");
  return get<float>(frame_data(frame) + layout_.positions_offset() + 4 * k);
}

double Recording::signal(std::size_t frame, std::size_t k) const {
  if (k >= layout_.signals) throw std::out_of_range("recording signal index");
  return get<double>(frame_data(frame) + layout_.signals_offset() + 8 * k);
}

}  // namespace dyson::runtime::recording
