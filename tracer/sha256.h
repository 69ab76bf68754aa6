// SHA-256 through OpenSSL's libcrypto, for the provenance metadata in every image.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

namespace gt::tracer {

std::string sha256Hex(std::string_view bytes);
// Streams the file; throws std::runtime_error naming the file when it cannot be read.
std::string sha256FileHex(const std::filesystem::path& file);

}  // namespace gt::tracer
