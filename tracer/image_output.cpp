#include "tracer/image_output.h"

#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <system_error>

#include <OpenImageIO/half.h>
#include <OpenImageIO/imageio.h>
#include <glm/common.hpp>

#include "materials/colormap.h"

namespace gt::tracer {
namespace fs = std::filesystem;
using OIIO::TypeDesc;

namespace {

std::string lowerExtension(const fs::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

const char* pixelTypeName(scene::PixelType type) {
  switch (type) {
    case scene::PixelType::Auto:
      return "auto";
    case scene::PixelType::UInt8:
      return "uint8";
    case scene::PixelType::UInt16:
      return "uint16";
    case scene::PixelType::Half:
      return "half";
    case scene::PixelType::Float:
      return "float";
  }
  return "?";
}

TypeDesc oiioType(scene::PixelType type) {
  switch (type) {
    case scene::PixelType::UInt8:
      return TypeDesc::UINT8;
    case scene::PixelType::UInt16:
      return TypeDesc::UINT16;
    case scene::PixelType::Half:
      return TypeDesc::HALF;
    default:
      return TypeDesc::FLOAT;
  }
}

bool isInteger(scene::PixelType type) {
  return type == scene::PixelType::UInt8 || type == scene::PixelType::UInt16;
}

// Display-referred integer files hold sRGB-encoded, unassociated colour; linear float files
// hold premultiplied linear colour, as EXR specifies.
glm::vec4 encodePixel(const glm::vec4& premultiplied, bool integerEncoding) {
  if (!integerEncoding) return premultiplied;
  const float a = premultiplied.a;
  glm::vec3 c(premultiplied);
  if (a > 0.0f) c /= a;
  c = glm::clamp(c, glm::vec3(0.0f), glm::vec3(1.0f));
  return {materials::linearToSrgb(c.r), materials::linearToSrgb(c.g), materials::linearToSrgb(c.b),
          std::clamp(a, 0.0f, 1.0f)};
}

std::string metadataBlock(const ImageMetadata& m) {
  std::string text = "glyphtrace ";
  text += m.version;
  text += "\nscene_sha256 = ";
  text += m.sceneSha256;
  text += "\nseed = ";
  text += std::to_string(m.seed);
  text += "\n";
  for (const auto& [k, v] : m.extra) text.append(k).append(" = ").append(v).append("\n");
  text += "--- resolved scene ---\n";
  text += m.resolvedScene;
  return text;
}

void appendBytes(std::vector<unsigned char>& out, const void* data, std::size_t n) {
  const auto* p = static_cast<const unsigned char*>(data);
  out.insert(out.end(), p, p + n);
}

void appendChannel(std::vector<unsigned char>& out, float value, const TypeDesc& type) {
  if (type == TypeDesc::HALF) {
    const half h(value);
    appendBytes(out, &h, sizeof h);
  } else {
    appendBytes(out, &value, sizeof value);
  }
}

}  // namespace

ImageFormat formatForPath(const fs::path& path) {
  const std::string ext = lowerExtension(path);
  if (ext == ".png") return ImageFormat::Png;
  if (ext == ".tif" || ext == ".tiff") return ImageFormat::Tiff;
  if (ext == ".exr") return ImageFormat::Exr;
  throw OutputError(path.string() + ": unsupported image extension '" + ext +
                    "'; allowed: .png, .tif, .tiff, .exr");
}

scene::PixelType resolvePixelType(ImageFormat format, scene::PixelType requested) {
  using P = scene::PixelType;
  std::vector<P> allowed;
  const char* name = "";
  switch (format) {
    case ImageFormat::Png:
      allowed = {P::UInt8, P::UInt16};
      name = "PNG";
      break;
    case ImageFormat::Tiff:
      allowed = {P::UInt16, P::UInt8, P::Float};
      name = "TIFF";
      break;
    case ImageFormat::Exr:
      allowed = {P::Half, P::Float};
      name = "OpenEXR";
      break;
  }
  if (requested == P::Auto) return allowed.front();
  if (std::find(allowed.begin(), allowed.end(), requested) != allowed.end()) return requested;
  std::string list;
  for (P p : allowed) list += std::string(list.empty() ? "" : ", ") + pixelTypeName(p);
  throw OutputError(std::string("output.pixel_type: '") + pixelTypeName(requested) +
                    "' is not available for " + name + " files; allowed: auto, " + list);
}

void checkOutputWritable(const fs::path& path) {
  std::error_code ec;
  // A folder first: "it is a folder" says more than "no extension".
  if (fs::is_directory(path, ec)) {
    throw OutputError(path.string() + ": cannot write: it is a folder");
  }
  formatForPath(path);
  checkFileWritable(path);
}

void checkFileWritable(const fs::path& path) {
  std::error_code ec;
  if (fs::is_directory(path, ec)) {
    throw OutputError(path.string() + ": cannot write: it is a folder");
  }
  const fs::path dir = path.parent_path().empty() ? fs::path(".") : path.parent_path();
  if (!fs::is_directory(dir, ec)) {
    throw OutputError(path.string() + ": cannot write: folder '" + dir.string() +
                      "' is not an existing folder");
  }
  if (::access(dir.c_str(), W_OK) != 0) {
    throw OutputError(path.string() + ": cannot write to folder '" + dir.string() +
                      "': " + std::strerror(errno));
  }
  if (fs::exists(path, ec) && ::access(path.c_str(), W_OK) != 0) {
    throw OutputError(path.string() + ": cannot overwrite: " + std::strerror(errno));
  }
}

fs::path temporaryPathFor(const fs::path& path) {
  // Same folder (so the rename is atomic on one file system) and the same extension (OIIO
  // picks the writer by extension); the pid keeps concurrent renders apart.
  // Built by appending: GCC 12 warns (-Wrestrict, a known false positive) on the "." + ... chain.
  std::string name = ".";
  name += path.stem().string();
  name += ".tmp-";
  name += std::to_string(::getpid());
  name += path.extension().string();
  return path.parent_path() / name;
}

void writeImage(const fs::path& path, const ImageFilm& film, const OutputOptions& options,
                const ImageMetadata& metadata) {
  const ImageFormat format = formatForPath(path);
  const scene::PixelType pixelType = resolvePixelType(format, options.pixelType);
  const bool integer = isInteger(pixelType);
  const bool exr = format == ImageFormat::Exr;
  const int colorChannels = options.transparent ? 4 : 3;
  const int width = film.width();
  const int height = film.height();

  OIIO::ImageSpec spec(width, height, colorChannels, oiioType(pixelType));
  spec.channelnames = {"R", "G", "B"};
  if (options.transparent) {
    spec.channelnames.emplace_back("A");
    spec.alpha_channel = 3;
  }
  if (exr) {
    const TypeDesc colorType = oiioType(pixelType);
    spec.channelformats.assign(colorChannels, colorType);
    for (const char* aov : {"Z", "N.x", "N.y", "N.z", "AO"}) {
      spec.channelnames.emplace_back(aov);
      // Depth needs float's range; the rest follow the colour type.
      spec.channelformats.emplace_back(std::string(aov) == "Z" ? TypeDesc::FLOAT : colorType);
    }
    spec.channelnames.emplace_back("id");
    spec.channelformats.emplace_back(TypeDesc::UINT32);
    spec.nchannels = static_cast<int>(spec.channelnames.size());
    spec.z_channel = colorChannels;
    spec.attribute("compression", "zip");
  }
  spec.attribute("oiio:ColorSpace", integer ? "sRGB" : "Linear");
  if (integer && options.transparent) spec.attribute("oiio:UnassociatedAlpha", 1);
  spec.attribute("Software", ("glyphtrace " + metadata.version).c_str());
  spec.attribute("glyphtrace:version", metadata.version);
  spec.attribute("glyphtrace:scene_sha256", metadata.sceneSha256);
  spec.attribute("glyphtrace:scene", metadata.resolvedScene);
  spec.attribute("glyphtrace:seed", std::to_string(metadata.seed));
  for (const auto& [k, v] : metadata.extra) spec.attribute("glyphtrace:" + k, v);
  spec.attribute("ImageDescription", metadataBlock(metadata));

  const fs::path tmp = temporaryPathFor(path);
  auto out = OIIO::ImageOutput::create(tmp.string());
  if (!out) {
    throw OutputError(path.string() + ": no image writer: " + OIIO::geterror());
  }
  auto fail = [&](const std::string& what) {
    std::error_code ec;
    fs::remove(tmp, ec);
    throw OutputError(path.string() + ": " + what + ": " + out->geterror());
  };
  if (!out->open(tmp.string(), spec)) fail("cannot open for writing");

  bool ok = true;
  if (exr) {
    // Channels of mixed types: pack each pixel natively, one scanline at a time.
    const TypeDesc colorType = oiioType(pixelType);
    std::vector<unsigned char> line;
    for (int y = 0; y < height && ok; ++y) {
      line.clear();
      for (int x = 0; x < width; ++x) {
        const PixelResult& p = film.at(x, y);
        for (int c = 0; c < colorChannels; ++c) appendChannel(line, p.rgba[c], colorType);
        appendChannel(line, p.depth, TypeDesc::FLOAT);
        for (int c = 0; c < 3; ++c) appendChannel(line, p.normal[c], colorType);
        appendChannel(line, p.ao, colorType);
        appendBytes(line, &p.id, sizeof p.id);
      }
      ok = out->write_scanline(y, 0, TypeDesc::UNKNOWN, line.data());
    }
  } else {
    std::vector<float> line(static_cast<std::size_t>(width) * colorChannels);
    for (int y = 0; y < height && ok; ++y) {
      for (int x = 0; x < width; ++x) {
        const glm::vec4 v = encodePixel(film.at(x, y).rgba, integer);
        for (int c = 0; c < colorChannels; ++c)
          line[static_cast<std::size_t>(x) * colorChannels + c] = v[c];
      }
      ok = out->write_scanline(y, 0, TypeDesc::FLOAT, line.data());
    }
  }
  if (!ok) fail("write failed");
  if (!out->close()) fail("cannot finish the file");
  out.reset();

  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) {
    fs::remove(tmp, ec);
    throw OutputError(path.string() +
                      ": cannot move the finished image into place: " + ec.message());
  }
}

void writeTextFile(const std::filesystem::path& path, const std::string& text) {
  checkFileWritable(path);
  const fs::path tmp = temporaryPathFor(path);
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out.write(text.data(), static_cast<std::streamsize>(text.size()));
    out.flush();
    if (!out) {
      std::error_code ec;
      fs::remove(tmp, ec);
      throw OutputError(path.string() + ": cannot write the file");
    }
  }
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) {
    fs::remove(tmp, ec);
    throw OutputError(path.string() +
                      ": cannot move the finished file into place: " + ec.message());
  }
}

}  // namespace gt::tracer
