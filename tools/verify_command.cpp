#include "tools/verify_command.h"

#include <cstdio>
#include <exception>
#include <filesystem>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "glyphtrace/version.h"
#include "tools/progress.h"
#include "tracer/image_output.h"
#include "tracer/sha256.h"
#include "tracer/verify.h"

namespace gt::tools {
namespace fs = std::filesystem;

namespace {

// Prints each data file that is missing or changed; returns how many are.
std::size_t checkDataFiles(const std::vector<tracer::DataFileRecord>& files) {
  std::size_t bad = 0;
  for (const tracer::DataFileRecord& f : files) {
    std::error_code ec;
    if (!fs::is_regular_file(f.path, ec)) {
      std::printf("data: %s: missing\n", f.path.c_str());
      ++bad;
      continue;
    }
    const std::string now = tracer::sha256FileHex(f.path);
    if (now != f.sha256) {
      std::printf("data: %s: changed (sha256 was %s, now %s)\n", f.path.c_str(), f.sha256.c_str(),
                  now.c_str());
      ++bad;
    }
  }
  return bad;
}

std::string rectText(const tracer::TileRect& r) {
  return "(" + std::to_string(r.x0) + "," + std::to_string(r.y0) + ")-(" + std::to_string(r.x1) +
         "," + std::to_string(r.y1) + ")";
}

}  // namespace

int runVerify(const VerifyOptions& o) {
  try {
    const fs::path image = fs::absolute(o.image);
    tracer::ImageCheck check(image);
    const tracer::ImageMetadata& provenance = check.metadata();
    if (const std::string renderer = provenance.extraValue(tracer::kRendererKey); !renderer.empty())
      throw std::runtime_error(image.string() + ": made by " + renderer +
                               ", not by glyphtrace render; verify re-renders traced images only");

    const std::vector<tracer::DataFileRecord> dataFiles =
        tracer::parseDataFiles(provenance.extraValue(tracer::kDataFilesKey), image);
    if (const std::size_t bad = checkDataFiles(dataFiles); bad > 0) {
      std::printf(
          "not re-rendered: %zu of %zu data files %s missing or changed, so the render "
          "cannot give the same image\n",
          bad, dataFiles.size(), bad == 1 ? "is" : "are");
      return 1;
    }
    if (!o.quiet) {
      if (dataFiles.empty())
        std::printf("data: no data files recorded\n");
      else
        std::printf("data: %zu file%s unchanged\n", dataFiles.size(),
                    dataFiles.size() == 1 ? "" : "s");
    }
    if (provenance.version != kVersion)
      std::fprintf(stderr,
                   "glyphtrace: warning: %s was made by glyphtrace %s, this is %s: a difference "
                   "may come from the renderer rather than the inputs\n",
                   image.c_str(), provenance.version.c_str(), kVersion);

    check.prepare(o.threads);
    const std::vector<tracer::TileRect>& tiles = check.tiles();
    std::vector<std::size_t> chosen;
    if (o.sample && *o.sample < tiles.size()) {
      const std::uint64_t seed = o.seed.value_or(std::random_device{}());
      chosen = tracer::drawTiles(tiles.size(), *o.sample, seed);
      if (!o.quiet) {
        std::string list;
        for (const std::size_t t : chosen) list += (list.empty() ? "" : ", ") + rectText(tiles[t]);
        std::printf("tiles: %zu of %zu, drawn with --seed %llu: %s\n", chosen.size(), tiles.size(),
                    static_cast<unsigned long long>(seed), list.c_str());
      }
    } else {
      chosen.resize(tiles.size());
      for (std::size_t i = 0; i < tiles.size(); ++i) chosen[i] = i;
      if (!o.quiet)
        std::printf("tiles: all %zu (%d pixels square)\n", tiles.size(), check.tileSize());
    }
    std::fflush(stdout);

    ProgressReporter reporter(o.quiet, stderr);
    const tracer::VerifyResult result =
        check.compare(chosen, [&](const tracer::RenderProgress& p) { reporter.update(p); });
    reporter.finish(result.stats);
    if (const std::optional<tracer::TileDifference>& d = result.difference) {
      std::printf(
          "differs: tile %s, largest difference: channel %s at pixel (%d,%d): file %s vs "
          "render %s\n",
          rectText(d->tile).c_str(), d->channel.c_str(), d->x, d->y, d->fileValue.c_str(),
          d->renderValue.c_str());
      if (!o.quiet)
        std::printf("%zu of %d pixels of that tile differ; later tiles were not compared\n",
                    d->pixels, d->tile.area());
      return 1;
    }
    if (chosen.size() == tiles.size())
      std::printf("identical\n");
    else
      std::printf("identical (%zu of %zu tiles re-rendered)\n", chosen.size(), tiles.size());
    return 0;
  } catch (const tracer::ImageDiffers& e) {
    std::printf("differs: %s\n", e.what());
  } catch (const std::exception& e) {
    std::fflush(stdout);
    std::fprintf(stderr, "glyphtrace: error: %s\n", e.what());
  }
  return 1;
}

}  // namespace gt::tools
