// RFC 4648 base64, for what a recording embeds (mesh files) and what a browser hands back
// (screenshots, as PNG in base64).
#pragma once

#include <optional>
#include <string>
#include <string_view>

namespace dyson::runtime::recording {

// With padding.
std::string base64_encode(std::string_view bytes);
// Padding optional; nullopt for a character outside the alphabet or misplaced padding.
std::optional<std::string> base64_decode(std::string_view text);

}  // namespace dyson::runtime::recording
