#include "sim/io/image_header.h"

#include <cstdint>
#include <fstream>
#include <string>

namespace hapnav::sim {
namespace {

constexpr std::size_t kMaxHeaderBytes = 1 << 20;

std::uint32_t Big(const std::string& b, std::size_t at, int bytes) {
  std::uint32_t v = 0;
  for (int i = 0; i < bytes; ++i) v = (v << 8) | static_cast<unsigned char>(b[at + static_cast<std::size_t>(i)]);
  return v;
}

std::uint32_t Little(const std::string& b, std::size_t at, int bytes) {
  std::uint32_t v = 0;
  for (int i = bytes - 1; i >= 0; --i) v = (v << 8) | static_cast<unsigned char>(b[at + static_cast<std::size_t>(i)]);
  return v;
}

std::optional<ImageSize> Png(const std::string& b) {
  // Signature (8), IHDR length (4) and type (4), then width and height (4 each, big-endian).
  if (b.size() < 24 || b.compare(12, 4, "IHDR") != 0) return std::nullopt;
  return ImageSize{static_cast<double>(Big(b, 16, 4)), static_cast<double>(Big(b, 20, 4))};
}

std::optional<ImageSize> Jpeg(const std::string& b) {
  std::size_t at = 2;  // after SOI
  while (at + 9 <= b.size()) {
    if (static_cast<unsigned char>(b[at]) != 0xFF) return std::nullopt;
    const unsigned marker = static_cast<unsigned char>(b[at + 1]);
    if (marker == 0xFF) {  // fill byte
      ++at;
      continue;
    }
    const bool sof = marker >= 0xC0 && marker <= 0xCF && marker != 0xC4 && marker != 0xC8 && marker != 0xCC;
    if (sof) return ImageSize{static_cast<double>(Big(b, at + 7, 2)), static_cast<double>(Big(b, at + 5, 2))};
    at += 2 + Big(b, at + 2, 2);  // the segment's length counts its own two bytes
  }
  return std::nullopt;
}

std::optional<ImageSize> Tiff(const std::string& b) {
  const bool little = b.compare(0, 4, std::string("II*\0", 4)) == 0;
  auto get = [&](std::size_t at, int bytes) { return little ? Little(b, at, bytes) : Big(b, at, bytes); };
  const std::size_t ifd = get(4, 4);
  if (ifd + 2 > b.size()) return std::nullopt;
  const std::size_t entries = get(ifd, 2);
  ImageSize size;
  for (std::size_t e = 0; e < entries && ifd + 2 + 12 * (e + 1) <= b.size(); ++e) {
    const std::size_t at = ifd + 2 + 12 * e;
    const unsigned tag = get(at, 2), type = get(at + 2, 2);
    const double value = type == 3 ? get(at + 8, 2) : type == 4 ? get(at + 8, 4) : 0;
    if (tag == 256) size.width = value;
    if (tag == 257) size.height = value;
  }
  if (size.width > 0 && size.height > 0) return size;
  return std::nullopt;
}

}  // namespace

std::optional<ImageSize> ReadImageSize(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::string b(kMaxHeaderBytes, '\0');
  in.read(b.data(), static_cast<std::streamsize>(b.size()));
  b.resize(static_cast<std::size_t>(in.gcount()));
  if (b.size() >= 8 && b.compare(0, 8, "\x89PNG\r\n\x1a\n") == 0) return Png(b);
  if (b.size() >= 3 && static_cast<unsigned char>(b[0]) == 0xFF && static_cast<unsigned char>(b[1]) == 0xD8)
    return Jpeg(b);
  if (b.size() >= 8 &&
      (b.compare(0, 4, std::string("II*\0", 4)) == 0 || b.compare(0, 4, std::string("MM\0*", 4)) == 0)) {
    return Tiff(b);
  }
  return std::nullopt;
}

}  // namespace hapnav::sim
