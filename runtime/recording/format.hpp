// The recording file format, version 1 (docs/recording.md is its specification): the constants
// and the frame layout shared by the writer, the reader and their tests.
#pragma once

#include <cstddef>
#include <cstdint>

namespace dyson::runtime::recording {

inline constexpr char kMagic[8] = {'D', 'Y', 'S', 'O', 'N', 'R', 'E', 'C'};
inline constexpr std::uint32_t kVersion = 1;
inline constexpr std::size_t kPreambleBytes = 16;  // magic, version, header length

// Record tags.
enum class RecordTag : std::uint32_t { frame = 1, iteration_end = 2 };
inline constexpr std::size_t kRecordHeadBytes = 8;  // u32 tag, u32 payload length
inline constexpr std::size_t kIterationEndBytes = 16;

// How an iteration ended (the iteration-end record).
enum class IterationEnd : std::uint32_t { time_limit = 0, failed = 1, succeeded = 2 };

// Per body: position x y z, quaternion x y z w (world). Per contact point: position x y z, state,
// normal force, total force x y z.
inline constexpr std::size_t kFloatsPerBody = 7;
inline constexpr std::size_t kFloatsPerContact = 8;
enum class ContactState : std::uint32_t { free = 0, sticking = 1, sliding = 2 };

constexpr std::size_t round_up_to_8(std::size_t n) {
  return (n + 7) / 8 * 8;
}

// Where each field of a frame lies, in bytes from the payload's start.
struct FrameLayout {
  std::size_t bodies = 0, contacts = 0, positions = 0, signals = 0;

  static constexpr std::size_t time_offset = 0;
  static constexpr std::size_t iteration_offset = 8;
  static constexpr std::size_t poses_offset = 16;
  std::size_t contacts_offset() const { return poses_offset + 4 * kFloatsPerBody * bodies; }
  std::size_t positions_offset() const {
    return contacts_offset() + 4 * kFloatsPerContact * contacts;
  }
  std::size_t signals_offset() const { return round_up_to_8(positions_offset() + 4 * positions); }
  std::size_t frame_bytes() const { return signals_offset() + 8 * signals; }
};

}  // namespace dyson::runtime::recording
