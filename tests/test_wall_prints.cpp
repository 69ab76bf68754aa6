// Wall prints (issue 7): the tile queue's window, streaming tiled and scanline files, the
// checkpoint and resume, the memory estimate, DPI metadata, a 20,000² render in bounded memory,
// and MPI renders byte-identical to single-process ones.
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <random>
#include <set>
#include <thread>

#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>

#include "cli_support.h"
#include "scene/scene_parser.h"
#include "tracer/checkpoint.h"
#include "tracer/image_output.h"
#include "tracer/memory_estimate.h"
#include "tracer/pipeline.h"
#include "tracer/render_job.h"
#include "tracer/tile_queue.h"

namespace fs = std::filesystem;
using namespace gt;
using test::glyphtrace;
using test::quote;
using test::readFile;
using test::RunResult;
using test::TempDir;
using test::writeFile;

namespace {

// A small quake scene with every kind of pixel: glyphs, background, AO.
std::string smallScene(const fs::path& out, int width = 96, int height = 64,
                       const std::string& extra = "") {
  return "[output]\nfile = \"" + out.string() + "\"\nwidth = " + std::to_string(width) +
         "\nheight = " + std::to_string(height) + "\nsamples = 2\n" +
         (extra.find("tile_size") == std::string::npos ? "tile_size = 16\n" : "") + extra +
         "\n[lighting.ao]\nsamples = 4\n";
}

frame::PreparedFrame frameOf(const std::string& text) {
  return frame::prepareFrame(scene::parseScene(text, "wall.toml"));
}

// Every channel of every pixel of an image, as floats.
std::vector<float> pixelsOf(const fs::path& path, OIIO::ImageSpec* specOut = nullptr) {
  auto in = OIIO::ImageInput::open(path.string());
  if (!in) return {};
  const OIIO::ImageSpec& spec = in->spec();
  std::vector<float> px(static_cast<std::size_t>(spec.width) * spec.height * spec.nchannels);
  in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, px.data());
  if (specOut != nullptr) *specOut = spec;
  return px;
}

tracer::ImageMetadata someMetadata() {
  tracer::ImageMetadata m;
  m.version = "test";
  m.sceneSha256 = "0";
  m.resolvedScene = "format = 1\n";
  m.timestamp = 0;
  return m;
}

// A film with a different value in every channel of every pixel.
tracer::ImageFilm patternFilm(int width, int height) {
  tracer::ImageFilm film(width, height);
  for (const tracer::TileRect& r : tracer::makeTiles(width, height, width)) {
    tracer::TileBuffer t{r, {}};
    for (int y = r.y0; y < r.y1; ++y)
      for (int x = r.x0; x < r.x1; ++x) {
        const float u = static_cast<float>(x) / static_cast<float>(width);
        const float v = static_cast<float>(y) / static_cast<float>(height);
        t.pixels.push_back({glm::vec4(u, v, u * v, 1.0f), 1.0f + u, glm::vec3(0.0f, 0.0f, 1.0f), v,
                            static_cast<std::uint32_t>(y * width + x)});
      }
    film.consume(t);
  }
  return film;
}

std::vector<tracer::TileBuffer> tilesOf(const tracer::ImageFilm& film, int tileSize) {
  std::vector<tracer::TileBuffer> tiles;
  for (const tracer::TileRect& r : tracer::makeTiles(film.width(), film.height(), tileSize)) {
    tracer::TileBuffer t{r, {}};
    for (int y = r.y0; y < r.y1; ++y)
      for (int x = r.x0; x < r.x1; ++x) t.pixels.push_back(film.at(x, y));
    tiles.push_back(std::move(t));
  }
  return tiles;
}

}  // namespace

// ------------------------------------------------------------------------------ tile queue

TEST(TileQueue, HandsOutEveryTileOnceInOrderWithinTheWindow) {
  constexpr std::size_t kTiles = 2000;
  constexpr std::size_t kWindow = 7;
  tracer::TileQueue queue(kTiles, kWindow);
  std::atomic<std::size_t> maxAhead{0};
  std::mutex mutex;
  std::set<std::size_t> finished;
  std::size_t firstNeeded = 0;
  std::vector<std::size_t> taken;
  auto worker = [&](unsigned seed) {
    std::mt19937 rng(seed);
    while (const std::optional<std::size_t> t = queue.next()) {
      {
        std::lock_guard lock(mutex);
        taken.push_back(*t);
        maxAhead = std::max<std::size_t>(maxAhead, *t - firstNeeded);
      }
      std::this_thread::sleep_for(std::chrono::microseconds(rng() % 50));
      std::lock_guard lock(mutex);
      finished.insert(*t);
      while (finished.count(firstNeeded) > 0) ++firstNeeded;
      queue.retireBelow(firstNeeded);
    }
  };
  std::vector<std::thread> threads;
  for (unsigned i = 0; i < 4; ++i) threads.emplace_back(worker, i + 1);
  for (std::thread& t : threads) t.join();
  ASSERT_EQ(taken.size(), kTiles);
  EXPECT_EQ(std::set<std::size_t>(taken.begin(), taken.end()).size(), kTiles);
  EXPECT_LT(maxAhead.load(), kWindow) << "a tile went out past the window";
  EXPECT_TRUE(queue.exhausted());
}

TEST(TileQueue, TryNextNeverBlocksAndCloseWakesTakers) {
  tracer::TileQueue queue(10, 2);
  EXPECT_EQ(queue.tryNext(), 0u);
  EXPECT_EQ(queue.tryNext(), 1u);
  EXPECT_FALSE(queue.tryNext()) << "the window of 2 is full";
  EXPECT_FALSE(queue.exhausted());
  std::atomic<bool> woke{false};
  std::thread blocked([&] {
    EXPECT_FALSE(queue.next());  // woken by close(), not given a tile
    woke = true;
  });
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  EXPECT_FALSE(woke.load());
  queue.close();
  blocked.join();
  EXPECT_TRUE(woke.load());
  EXPECT_TRUE(queue.exhausted());
}

// ------------------------------------------------------------------------------ streaming files

// Tiles in a shuffled order reach the file as the same pixels a whole film writes, for tiled
// TIFF and EXR and for strips of PNG and TIFF.
TEST(ImageWriter, ShuffledTilesGiveTheSamePixelsAsTheWholeFilm) {
  TempDir dir("gt-wall");
  const tracer::ImageFilm film = patternFilm(100, 70);
  struct Case {
    const char* name;
    bool tiled;
    scene::PixelType type;
  };
  for (const Case& c :
       {Case{"a.tif", true, scene::PixelType::UInt16}, Case{"b.exr", true, scene::PixelType::Float},
        Case{"c.png", false, scene::PixelType::UInt8},
        Case{"d.tif", false, scene::PixelType::UInt16},
        Case{"e.exr", false, scene::PixelType::Half}}) {
    SCOPED_TRACE(c.name);
    tracer::OutputOptions whole;
    whole.pixelType = c.type;
    tracer::writeImage(dir / (std::string("ref-") + c.name), film, whole, someMetadata());

    tracer::OutputOptions o = whole;
    o.tiled = c.tiled;
    o.tileSize = 16;
    std::vector<tracer::TileBuffer> tiles = tilesOf(film, 16);
    std::shuffle(tiles.begin(), tiles.end(), std::mt19937(7));
    {
      tracer::ImageWriter writer(dir / c.name, 100, 70, 16, o, someMetadata());
      for (const tracer::TileBuffer& t : tiles) writer.consume(t);
      writer.finish();
    }
    OIIO::ImageSpec spec;
    const std::vector<float> got = pixelsOf(dir / c.name, &spec);
    EXPECT_EQ(spec.tile_width, c.tiled ? 16 : 0);
    EXPECT_EQ(got, pixelsOf(dir / (std::string("ref-") + c.name)));
    EXPECT_FALSE(got.empty());
  }
  // Nothing but the images (no temporaries).
  EXPECT_EQ(dir.fileCount(), 10u);
}

// Fed through a tile queue whose window follows the writer, as renders are, the writer holds
// the window's tiles (tiled) or a strip and the window (scanline), never the image.
TEST(ImageWriter, TheQueueWindowBoundsWhatIsHeld) {
  TempDir dir("gt-wall");
  constexpr int kWidth = 512, kHeight = 512, kTile = 32;
  const tracer::ImageFilm film = patternFilm(kWidth, kHeight);
  const std::vector<tracer::TileBuffer> tiles = tilesOf(film, kTile);
  for (const bool tiled : {true, false}) {
    SCOPED_TRACE(tiled ? "tiled" : "strips");
    tracer::OutputOptions o;
    o.tiled = tiled;
    o.tileSize = kTile;
    tracer::ImageWriter writer(dir / "in-order.tif", kWidth, kHeight, kTile, o, someMetadata());
    const std::size_t tilesX = kWidth / kTile;
    const std::size_t window = tiled ? 4 : tilesX + 4;
    tracer::TileQueue queue(tiles.size(), window);
    writer.onRetire([&](std::size_t first) { queue.retireBelow(first); });
    std::vector<std::thread> workers;
    for (int w = 0; w < 2; ++w)
      workers.emplace_back([&] {
        while (const std::optional<std::size_t> t = queue.next()) writer.consume(tiles[*t]);
      });
    for (std::thread& w : workers) w.join();
    writer.finish();
    const std::size_t tileBytes = kTile * kTile * writer.pixelBytes();
    const std::size_t stripBytes = kWidth * kTile * writer.pixelBytes();
    const std::size_t image = kWidth * kHeight * writer.pixelBytes();
    // A taker may hold one tile past the window while the writer retires the one before.
    EXPECT_LE(writer.peakBufferedBytes(), tiled ? (window + 1) * tileBytes : 3 * stripBytes);
    EXPECT_LT(writer.peakBufferedBytes(), image / 4);
    EXPECT_EQ(pixelsOf(dir / "in-order.tif").size(), std::size_t{kWidth} * kHeight * 3);
  }
}

TEST(ImageWriter, AnUnfinishedWriterLeavesNoFileAndBadLayoutsAreNamed) {
  TempDir dir("gt-wall");
  {
    tracer::OutputOptions o;
    tracer::ImageWriter writer(dir / "never.png", 64, 64, 16, o, someMetadata());
    writer.consume(tilesOf(patternFilm(64, 64), 16).front());
  }  // destroyed without finish(): an interrupt or an error
  EXPECT_EQ(dir.fileCount(), 0u);

  tracer::OutputOptions png;
  png.tiled = true;
  try {
    tracer::ImageWriter w(dir / "tiles.png", 64, 64, 16, png, someMetadata());
    FAIL() << "a tiled PNG was accepted";
  } catch (const tracer::OutputError& e) {
    EXPECT_NE(std::string(e.what()).find("PNG files have no tiles"), std::string::npos);
  }
  tracer::OutputOptions odd;
  odd.tiled = true;
  try {
    tracer::ImageWriter w(dir / "odd.tif", 64, 64, 24, odd, someMetadata());
    FAIL() << "24-pixel TIFF tiles were accepted";
  } catch (const tracer::OutputError& e) {
    EXPECT_NE(std::string(e.what()).find("multiple of 16"), std::string::npos);
  }
  EXPECT_EQ(dir.fileCount(), 0u);
}

TEST(ImageWriter, DpiIsWrittenForOiioAndImageMagick) {
  TempDir dir("gt-wall");
  const tracer::ImageFilm film = patternFilm(40, 30);
  for (const char* name : {"dpi.tif", "dpi.png"}) {
    SCOPED_TRACE(name);
    tracer::OutputOptions o;
    o.dpi = 300.0;
    tracer::writeImage(dir / name, film, o, someMetadata());
    auto in = OIIO::ImageInput::open((dir / name).string());
    ASSERT_TRUE(in);
    EXPECT_NEAR(in->spec().get_float_attribute("XResolution"), 300.0f, 0.01f);
    EXPECT_NEAR(in->spec().get_float_attribute("YResolution"), 300.0f, 0.01f);
    // PNG stores dots per metre: OIIO may read it back as inches or as centimetres.
    const std::string unit = in->spec().get_string_attribute("ResolutionUnit");
    EXPECT_TRUE(unit == "in" || unit == "inch") << unit;
    const RunResult id =
        test::run("identify -units PixelsPerInch -format '%x %y' " + quote((dir / name).string()));
    ASSERT_EQ(id.code, 0) << id.err;
    double x = 0.0, y = 0.0;
    ASSERT_EQ(std::sscanf(id.err.c_str(), "%lf %lf", &x, &y), 2) << id.err;
    EXPECT_NEAR(x, 300.0, 0.1) << id.err;
    EXPECT_NEAR(y, 300.0, 0.1) << id.err;
  }
}

// ------------------------------------------------------------------------------ checkpoint

TEST(Checkpoint, StoresLoadsAndDropsATornTail) {
  TempDir dir("gt-wall");
  const fs::path path = dir / "x.gtcheckpoint";
  const tracer::CheckpointIdentity id{"abc", 100, 70, 16};
  const std::vector<tracer::TileRect> rects = tracer::makeTiles(100, 70, 16);
  auto bytesOf = [](const tracer::TileRect& r) {
    std::vector<unsigned char> b(static_cast<std::size_t>(r.area()) * 6);
    for (std::size_t i = 0; i < b.size(); ++i) b[i] = static_cast<unsigned char>(i * 31 + r.x0);
    return b;
  };
  {
    auto cp = tracer::Checkpoint::create(path, id);
    for (std::size_t t = 0; t < 5; ++t) cp->store(rects[t], bytesOf(rects[t]));
    cp->store(rects[2], std::vector<unsigned char>(3, 0));  // stored once: left alone
    EXPECT_EQ(cp->storedTiles(), 5u);
  }
  {
    auto cp = tracer::Checkpoint::resume(path, id);
    EXPECT_EQ(cp->storedTiles(), 5u);
    for (std::size_t t = 0; t < 5; ++t) EXPECT_EQ(cp->load(t), bytesOf(rects[t])) << t;
    EXPECT_TRUE(cp->load(5).empty());
  }
  // A kill in the middle of the last record: that tile is dropped, the rest kept, and new
  // records follow the valid ones.
  fs::resize_file(path, fs::file_size(path) - 10);
  {
    auto cp = tracer::Checkpoint::resume(path, id);
    EXPECT_EQ(cp->storedTiles(), 4u);
    EXPECT_FALSE(cp->has(4));
    cp->store(rects[4], bytesOf(rects[4]));
    cp->store(rects[6], bytesOf(rects[6]));
  }
  auto cp = tracer::Checkpoint::resume(path, id);
  EXPECT_EQ(cp->storedTiles(), 6u);
  EXPECT_EQ(cp->load(4), bytesOf(rects[4]));
  EXPECT_EQ(cp->load(6), bytesOf(rects[6]));
}

// A record's raw size is outside its CRC: one that claims more than a tile can hold (a flipped
// bit, a hostile file) ends the valid part there, as a torn record does, instead of making
// load() allocate what it claims.
TEST(Checkpoint, ARecordClaimingMoreThanATileIsDropped) {
  TempDir dir("gt-wall");
  const fs::path path = dir / "x.gtcheckpoint";
  const tracer::CheckpointIdentity id{"abc", 100, 70, 16};
  const std::vector<tracer::TileRect> rects = tracer::makeTiles(100, 70, 16);
  const std::vector<unsigned char> bytes(16 * 16 * 4, 7);
  std::uintmax_t secondRecord = 0;
  {
    auto cp = tracer::Checkpoint::create(path, id);
    cp->store(rects[0], bytes);
    secondRecord = fs::file_size(path);
    cp->store(rects[1], bytes);
    cp->store(rects[2], bytes);
  }
  ASSERT_EQ(tracer::Checkpoint::resume(path, id)->storedTiles(), 3u);
  // The record head: magic, compressed size, tile (u64), CRC, raw size (tracer/checkpoint.h).
  for (const std::uint32_t claimed : {std::uint32_t{16 * 16 * 64 + 1}, std::uint32_t{0xfffffff0}}) {
    {
      std::fstream f(path, std::ios::in | std::ios::out | std::ios::binary);
      f.seekp(static_cast<std::streamoff>(secondRecord + 20));
      f.write(reinterpret_cast<const char*>(&claimed), sizeof claimed);
    }
    auto cp = tracer::Checkpoint::resume(path, id);
    EXPECT_EQ(cp->storedTiles(), 1u) << claimed;
    EXPECT_EQ(cp->load(0), bytes);
    EXPECT_FALSE(cp->has(1));
    EXPECT_EQ(fs::file_size(path), secondRecord);  // the rest dropped; new tiles follow tile 0
    cp->store(rects[1], bytes);
    cp->store(rects[2], bytes);
  }
}

TEST(Checkpoint, AnotherSceneSizeOrFileIsRefused) {
  TempDir dir("gt-wall");
  const fs::path path = dir / "y.gtcheckpoint";
  tracer::Checkpoint::create(path, {"abc", 100, 70, 16});
  auto messageOf = [&](const tracer::CheckpointIdentity& id) -> std::string {
    try {
      tracer::Checkpoint::resume(path, id);
    } catch (const tracer::CheckpointError& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_NE(messageOf({"abd", 100, 70, 16}).find("different scene"), std::string::npos);
  EXPECT_NE(messageOf({"abc", 100, 70, 32}).find("tiles of 16"), std::string::npos);
  EXPECT_NE(messageOf({"abc", 101, 70, 16}).find("100x70"), std::string::npos);
  writeFile(dir / "junk.gtcheckpoint", "not a checkpoint at all, just some text\n");
  try {
    tracer::Checkpoint::resume(dir / "junk.gtcheckpoint", {"abc", 100, 70, 16});
    FAIL();
  } catch (const tracer::CheckpointError& e) {
    EXPECT_NE(std::string(e.what()).find("not a glyphtrace checkpoint"), std::string::npos);
  }
  try {
    tracer::Checkpoint::resume(dir / "none.gtcheckpoint", {"abc", 100, 70, 16});
    FAIL();
  } catch (const tracer::CheckpointError& e) {
    EXPECT_NE(std::string(e.what()).find("no checkpoint to resume"), std::string::npos);
  }
}

// A render cancelled part way keeps its tiles; resumed, it writes the same bytes as a render
// never interrupted, rendering only the tiles that were missing.
TEST(RenderToFile, CancelledThenResumedIsByteIdentical) {
  TempDir dir("gt-wall");
  for (const char* name : {"r.exr", "r.png", "r.tif"}) {
    SCOPED_TRACE(name);
    const fs::path out = dir / name;
    const frame::PreparedFrame frame =
        frameOf(smallScene(out, 96, 64, std::string(name) == "r.tif" ? "tiled = true" : ""));
    tracer::RenderControl control;
    control.threads = 2;
    tracer::FileRenderOptions options;
    options.identity = "test binary";
    tracer::renderToFile(frame, control, out, options);
    const std::string uninterrupted = readFile(out);
    fs::remove(out);
    EXPECT_FALSE(fs::exists(tracer::Checkpoint::pathFor(out))) << "a finished render keeps none";

    std::atomic<bool> cancel{false};
    control.cancel = &cancel;
    control.progress = [&](const tracer::RenderProgress& p) {
      if (p.tilesDone >= 9) cancel = true;
    };
    const tracer::FileRenderResult stopped = tracer::renderToFile(frame, control, out, options);
    EXPECT_TRUE(stopped.stats.cancelled);
    EXPECT_FALSE(fs::exists(out));
    ASSERT_TRUE(fs::exists(stopped.checkpoint));

    cancel = false;
    control.progress = {};
    options.resume = true;
    const tracer::FileRenderResult resumed = tracer::renderToFile(frame, control, out, options);
    EXPECT_GE(resumed.resumedTiles, 9u);
    EXPECT_LT(resumed.resumedTiles, resumed.tiles);
    EXPECT_EQ(readFile(out), uninterrupted);
    EXPECT_FALSE(fs::exists(stopped.checkpoint));

    // A checkpoint of one scene does not resume another.
    tracer::FileRenderOptions fresh;
    fresh.identity = "test binary";
    cancel = false;
    control.progress = [&](const tracer::RenderProgress& p) {
      if (p.tilesDone >= 3) cancel = true;
    };
    tracer::renderToFile(frame, control, out, fresh);
    const frame::PreparedFrame other = frameOf(smallScene(
        out, 96, 64,
        std::string(name) == "r.tif" ? "tiled = true\nfilter = \"box\"" : "filter = \"box\""));
    control.progress = {};
    cancel = false;
    try {
      tracer::renderToFile(other, control, out, options);
      FAIL() << "resumed another scene's checkpoint";
    } catch (const tracer::CheckpointError& e) {
      EXPECT_NE(std::string(e.what()).find("different scene"), std::string::npos) << e.what();
    }
    // Nor does one written by another binary.
    fresh.identity = "another binary";
    cancel = false;
    control.progress = [&](const tracer::RenderProgress& p) {
      if (p.tilesDone >= 3) cancel = true;
    };
    tracer::renderToFile(frame, control, out, fresh);
    control.progress = {};
    cancel = false;
    EXPECT_THROW(tracer::renderToFile(frame, control, out, options), tracer::CheckpointError);
    fs::remove(tracer::Checkpoint::pathFor(out));
  }
}

// ------------------------------------------------------------------------------ memory

TEST(MemoryEstimate, ParsesSizesAndRefusesWhatDoesNotFit) {
  EXPECT_EQ(tracer::parseByteSize("512MiB", "--x"), std::size_t{512} << 20);
  EXPECT_EQ(tracer::parseByteSize("2.5G", "--x"), std::size_t{5} << 29);
  EXPECT_EQ(tracer::parseByteSize("1000", "--x"), 1000u);
  for (const char* bad : {"", "-3G", "12 parsecs", "nanG", "G"}) {
    try {
      tracer::parseByteSize(bad, "--max-memory");
      ADD_FAILURE() << bad;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("--max-memory"), std::string::npos);
      EXPECT_NE(std::string(e.what()).find("allowed"), std::string::npos);
    }
  }

  TempDir dir("gt-wall");
  // A poster-sized scanline file: its strip buffers dominate, and a tiled file would fit.
  const frame::PreparedFrame frame = frameOf(smallScene(dir / "p.tif", 60000, 40000));
  tracer::RenderControl control;
  control.threads = 2;
  tracer::FileRenderOptions options;
  const tracer::ImageLayout strips = tracer::layoutFor(frame, control, options, dir / "p.tif");
  const tracer::MemoryEstimate e = tracer::estimateMemory(frame, strips);
  EXPECT_GE(e.image, 60000u * 16 * 6) << "at least a strip of 16-bit RGB rows";
  EXPECT_GE(e.data, frame.glyphs.bytes());
  EXPECT_GE(e.bvh, frame.glyphs.count() * tracer::kBvhPeakBytesPerGlyph);
  const std::size_t limit = e.total() - e.image / 2;
  try {
    tracer::checkMemory(e, frame, strips, limit);
    FAIL() << "accepted " << e.describe() << " under " << limit;
  } catch (const tracer::OutputError& err) {
    const std::string m = err.what();
    EXPECT_NE(m.find("needs about"), std::string::npos) << m;
    EXPECT_NE(m.find("--max-memory"), std::string::npos) << m;
    EXPECT_NE(m.find("tiled file"), std::string::npos) << m;
  }
  EXPECT_NO_THROW(tracer::checkMemory(e, frame, strips, e.total()));
  // The renderer refuses before creating anything.
  options.maxMemory = limit;
  EXPECT_THROW(tracer::renderToFile(frame, control, dir / "p.tif", options), tracer::OutputError);
  EXPECT_EQ(dir.fileCount(), 0u);
}

// ------------------------------------------------------------------------------ the command

namespace {

std::string sceneFile(const TempDir& dir, const std::string& name, const std::string& extra,
                      int width, int height) {
  const fs::path p = dir / name;
  writeFile(p, smallScene(dir / "unused.png", width, height, extra));
  return quote(p.string());
}

}  // namespace

TEST(RenderCommand, KilledThenResumedIsByteIdentical) {
  TempDir dir("gt-wall");
  const std::string scene = sceneFile(dir, "k.toml", "", 400, 300);
  const std::string out = quote((dir / "k.tif").string());
  ASSERT_EQ(glyphtrace("render " + scene + " -o " + out + " -q").code, 0);
  const std::string uninterrupted = readFile(dir / "k.tif");
  fs::remove(dir / "k.tif");

  const pid_t pid = fork();
  if (pid == 0) {
    execl(GT_BINARY, GT_BINARY, "render", (dir / "k.toml").c_str(), "-o", (dir / "k.tif").c_str(),
          "-q", "--threads", "1", static_cast<char*>(nullptr));
    _exit(127);
  }
  // Kill once a few tiles are in the checkpoint, with no warning.
  const fs::path checkpoint = tracer::Checkpoint::pathFor(dir / "k.tif");
  for (int i = 0; i < 2000; ++i) {
    std::error_code ec;
    if (fs::exists(checkpoint, ec) && fs::file_size(checkpoint, ec) > 4096) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  kill(pid, SIGKILL);
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status));
  ASSERT_TRUE(fs::exists(checkpoint));
  ASSERT_FALSE(fs::exists(dir / "k.tif"));

  // Resuming with a changed scene is refused, and the checkpoint stays for the right one.
  const RunResult changed =
      glyphtrace("render " + scene + " -o " + out + " -q --resume --set output.filter=box");
  EXPECT_EQ(changed.code, 1);
  EXPECT_NE(changed.err.find("different scene"), std::string::npos) << changed.err;
  ASSERT_TRUE(fs::exists(checkpoint));

  const RunResult resumed = glyphtrace("render " + scene + " -o " + out + " --resume");
  ASSERT_EQ(resumed.code, 0) << resumed.err;
  EXPECT_NE(resumed.err.find("resumed:"), std::string::npos) << resumed.err;
  EXPECT_EQ(readFile(dir / "k.tif"), uninterrupted);
  // The killed render's temporary image is cleaned up; the checkpoint is gone.
  EXPECT_EQ(dir.fileCount(), 2u);

  // With nothing left to resume, --resume says so.
  const RunResult none = glyphtrace("render " + scene + " -o " + out + " -q --resume");
  EXPECT_EQ(none.code, 1);
  EXPECT_NE(none.err.find("no checkpoint to resume"), std::string::npos) << none.err;
}

TEST(RenderCommand, SigtermFlushesTheCheckpointAndSaysHowToResume) {
  TempDir dir("gt-wall");
  const std::string scene = sceneFile(dir, "t.toml", "", 800, 600);
  const fs::path out = dir / "t.exr";
  const std::string log = (dir / "log.txt").string();
  const pid_t pid = fork();
  if (pid == 0) {
    FILE* f = std::freopen(log.c_str(), "w", stderr);
    (void)f;
    execl(GT_BINARY, GT_BINARY, "render", (dir / "t.toml").c_str(), "-o", out.c_str(), "-q",
          static_cast<char*>(nullptr));
    _exit(127);
  }
  const fs::path checkpoint = tracer::Checkpoint::pathFor(out);
  for (int i = 0; i < 2000; ++i) {
    std::error_code ec;
    if (fs::exists(checkpoint, ec) && fs::file_size(checkpoint, ec) > 4096) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  kill(pid, SIGTERM);
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 130);
  const std::string err = readFile(log);
  EXPECT_NE(err.find("interrupted"), std::string::npos) << err;
  EXPECT_NE(err.find("--resume"), std::string::npos) << err;
  EXPECT_TRUE(fs::exists(checkpoint));
  EXPECT_FALSE(fs::exists(out));
  // Only the scene, the log and the checkpoint: no temporary image.
  EXPECT_EQ(dir.fileCount(), 3u);
  const RunResult resumed = glyphtrace("render " + quote((dir / "t.toml").string()) + " -o " +
                                       quote(out.string()) + " -q --resume");
  EXPECT_EQ(resumed.code, 0) << resumed.err;
  EXPECT_TRUE(fs::exists(out));
}

TEST(RenderCommand, MaxMemoryRefusesAndSaysWhatWouldFit) {
  TempDir dir("gt-wall");
  // Strips of 1024 rows of a 40,000-pixel-wide scanline file: half a gigabyte of buffers, where
  // a tiled file would hold a few tiles.
  const std::string scene = sceneFile(dir, "m.toml", "tile_size = 1024", 40000, 30000);
  const RunResult r = glyphtrace("render " + scene + " -o " + quote((dir / "m.tif").string()) +
                                 " -q --threads 2 --max-memory 400MiB");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("needs about"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("tiled file"), std::string::npos) << r.err;
  EXPECT_EQ(dir.fileCount(), 1u);
}

// 20,000 × 20,000 pixels (400 megapixels; 2.4 GB as 16-bit RGB) stream through a bounded
// memory: the peak resident set stays under kBound, whatever the image size.
TEST(RenderCommand, TwentyThousandSquaredTiledRenderStaysInBoundedMemory) {
#if defined(__SANITIZE_ADDRESS__)
  GTEST_SKIP() << "minutes under ASan; the Release suite runs it";
#endif
  constexpr long kBoundKiB = 400 * 1024;  // 400 MiB: a sixth of the image
  TempDir dir("gt-wall");
  // Few glyphs and no AO: the test measures memory, not shading.
  writeFile(dir / "big.toml",
            "[data]\ndims = [8, 8, 4]\n[output]\nfile = \"big.tif\"\nwidth = 20000\n"
            "height = 20000\nsamples = 1\ntiled = true\ntile_size = 64\nfilter = \"box\"\n"
            "filter_radius = 0.5\n[lighting.ao]\nsamples = 0\n");
  const pid_t pid = fork();
  if (pid == 0) {
    execl(GT_BINARY, GT_BINARY, "render", (dir / "big.toml").c_str(), "-q",
          static_cast<char*>(nullptr));
    _exit(127);
  }
  int status = 0;
  rusage usage{};
  wait4(pid, &status, 0, &usage);
  ASSERT_TRUE(WIFEXITED(status));
  ASSERT_EQ(WEXITSTATUS(status), 0);
  EXPECT_LT(usage.ru_maxrss, kBoundKiB) << "peak RSS " << usage.ru_maxrss << " KiB";
  auto in = OIIO::ImageInput::open((dir / "big.tif").string());
  ASSERT_TRUE(in);
  EXPECT_EQ(in->spec().width, 20000);
  EXPECT_EQ(in->spec().height, 20000);
  EXPECT_EQ(in->spec().tile_width, 64);
}

// ------------------------------------------------------------------------------ MPI

#if defined(GLYPHTRACE_HAVE_MPI)
namespace {
std::string mpirun(int ranks) {
  // OpenMPI's own allocations look like leaks to LeakSanitizer.
  return "ASAN_OPTIONS=detect_leaks=0 mpirun --allow-run-as-root --oversubscribe -np " +
         std::to_string(ranks) + " " + GT_BINARY;
}
}  // namespace

TEST(Mpi, ThreeRanksWriteTheSingleProcessBytes) {
  TempDir dir("gt-wall");
  for (const char* name : {"s.tif", "s.exr", "s.png"}) {
    SCOPED_TRACE(name);
    const std::string scene = sceneFile(dir, "s.toml", "", 200, 150);
    const std::string out = quote((dir / name).string());
    ASSERT_EQ(glyphtrace("render " + scene + " -o " + out + " -q").code, 0);
    const std::string single = readFile(dir / name);
    fs::remove(dir / name);
    const RunResult r = test::run(mpirun(3) + " render " + scene + " -o " + out + " -q");
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(readFile(dir / name), single);
  }
}

TEST(Mpi, RanksSplitTheFramesOfAnAnimation) {
  TempDir dir("gt-wall");
  const std::string scene = sceneFile(dir, "a.toml", "", 64, 48);
  const std::string pattern = quote((dir / "f_%02d.png").string());
  const RunResult r =
      test::run(mpirun(3) + " render " + scene + " --frames 0:4 -o " + pattern + " -q");
  ASSERT_EQ(r.code, 0) << r.err;
  for (int k = 0; k <= 4; ++k) {
    char name[16];
    std::snprintf(name, sizeof name, "f_%02d.png", k);
    ASSERT_TRUE(fs::exists(dir / name)) << name;
    const std::string parallel = readFile(dir / name);
    fs::remove(dir / name);
    ASSERT_EQ(glyphtrace("render " + scene + " --frames " + std::to_string(k) + ":" +
                         std::to_string(k) + " -o " + pattern + " -q")
                  .code,
              0);
    EXPECT_EQ(readFile(dir / name), parallel) << name;
  }
}
#endif
