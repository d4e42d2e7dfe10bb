// SHA-256 digests (nettle), as lowercase hex: what `sha256sum` prints.
#pragma once

#include <string>
#include <string_view>

namespace wiresim {

std::string Sha256Hex(std::string_view data);
// The digest of a file's contents; throws std::runtime_error when it cannot be read.
std::string Sha256OfFile(const std::string& path);

}  // namespace wiresim
