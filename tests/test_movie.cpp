// Movies (`glyphtrace render -o movie.mp4`, tracer/video_writer.h), read back with FFmpeg's own
// demuxer and decoder: the frame count, size and rate; each frame against the PNG still of the
// same frame; byte-identical encodes; a killed movie that resumes; and frame k of a camera path
// against the still of the same camera and data time.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <numeric>
#include <random>
#include <string>
#include <thread>
#include <vector>

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libswscale/swscale.h>
}

#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>

#include "cli_support.h"
#include "frame/prepared_frame.h"
#include "scene/camera_path.h"
#include "scene/scene_parser.h"
#include "tracer/pipeline.h"
#include "tracer/video_writer.h"

namespace gt {
namespace {
namespace fs = std::filesystem;
using test::glyphtrace;
using test::quote;
using test::readFile;
using test::TempDir;

const std::string kExample = std::string(GT_EXAMPLES_DIR) + "/quake.toml";
constexpr int kWidth = 160, kHeight = 90, kFrames = 6;
constexpr double kFps = 12.0;
// A turntable over a wave that grows: every frame differs from the one before.
const std::string kMovieArgs =
    "--width 160 --height 90 --samples 2 --quiet --set animation.fps=12 "
    "--set animation.duration=0.5 --set 'animation.data_time=[0.5, 0.9]' "
    "--set camera.orbit.degrees_per_second=60";

struct Decoded {
  int width = 0, height = 0;
  double fps = 0.0;
  std::vector<std::vector<unsigned char>> frames;  // RGB, 8 bits each
};

// The movie through libavformat's demuxer and libavcodec's decoder, back to sRGB RGB with the
// same BT.709 limited-range matrix the writer used.
Decoded decode(const fs::path& movie) {
  Decoded out;
  AVFormatContext* format = nullptr;
  if (avformat_open_input(&format, movie.c_str(), nullptr, nullptr) < 0) return out;
  avformat_find_stream_info(format, nullptr);
  const int index = av_find_best_stream(format, AVMEDIA_TYPE_VIDEO, -1, -1, nullptr, 0);
  AVStream* stream = format->streams[index];
  const AVCodec* decoder = avcodec_find_decoder(stream->codecpar->codec_id);
  AVCodecContext* codec = avcodec_alloc_context3(decoder);
  avcodec_parameters_to_context(codec, stream->codecpar);
  avcodec_open2(codec, decoder, nullptr);
  out.width = codec->width;
  out.height = codec->height;
  out.fps = av_q2d(stream->avg_frame_rate);
  SwsContext* sws =
      sws_getContext(out.width, out.height, codec->pix_fmt, out.width, out.height, AV_PIX_FMT_RGB24,
                     SWS_BICUBIC | SWS_ACCURATE_RND | SWS_BITEXACT, nullptr, nullptr, nullptr);
  const int* bt709 = sws_getCoefficients(SWS_CS_ITU709);
  sws_setColorspaceDetails(sws, bt709, 0, bt709, 1, 0, 1 << 16, 1 << 16);
  AVPacket* packet = av_packet_alloc();
  AVFrame* frame = av_frame_alloc();
  const auto drain = [&] {
    while (avcodec_receive_frame(codec, frame) == 0) {
      std::vector<unsigned char> rgb(static_cast<std::size_t>(out.width) * out.height * 3);
      unsigned char* dst[1] = {rgb.data()};
      const int stride[1] = {3 * out.width};
      sws_scale(sws, frame->data, frame->linesize, 0, out.height, dst, stride);
      out.frames.push_back(std::move(rgb));
    }
  };
  while (av_read_frame(format, packet) >= 0) {
    if (packet->stream_index == index) {
      avcodec_send_packet(codec, packet);
      drain();
    }
    av_packet_unref(packet);
  }
  avcodec_send_packet(codec, nullptr);
  drain();
  av_frame_free(&frame);
  av_packet_free(&packet);
  sws_freeContext(sws);
  avcodec_free_context(&codec);
  avformat_close_input(&format);
  return out;
}

std::vector<unsigned char> pngRgb(const fs::path& png) {
  auto in = OIIO::ImageInput::open(png.string());
  if (!in) return {};
  std::vector<unsigned char> rgb(static_cast<std::size_t>(in->spec().width) * in->spec().height *
                                 3);
  in->read_image(0, 0, 0, 3, OIIO::TypeDesc::UINT8, rgb.data());
  return rgb;
}

double psnr(const std::vector<unsigned char>& a, const std::vector<unsigned char>& b) {
  double sum = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) sum += (double(a[i]) - b[i]) * (double(a[i]) - b[i]);
  const double mse = sum / static_cast<double>(a.size());
  return mse == 0.0 ? 99.0 : 10.0 * std::log10(255.0 * 255.0 / mse);
}

TEST(Movie, DemuxerReadsTheFramesAndEachMatchesItsStill) {
  TempDir dir;
  const fs::path movie = dir / "m.mp4";
  // 4:2:0 chroma caps this scene's small saturated glyphs near 33-36 dB at any CRF (measured:
  // 36.1 to 32.8 at CRF 10); full chroma at CRF 10 gives 49 to 43 dB.
  test::RunResult r =
      glyphtrace("render " + quote(kExample) + " -o " + quote(movie.string()) + " " + kMovieArgs +
                 " --set output.video.pixel_format='\"yuv444p\"' "
                 "--set output.video.crf=10");
  ASSERT_EQ(r.code, 0) << r.err;
  r = glyphtrace("render " + quote(kExample) + " -o " + quote((dir / "f_%02d.png").string()) +
                 " --frames 0:" + std::to_string(kFrames - 1) + " " + kMovieArgs);
  ASSERT_EQ(r.code, 0) << r.err;
  const Decoded d = decode(movie);
  EXPECT_EQ(d.width, kWidth);
  EXPECT_EQ(d.height, kHeight);
  EXPECT_NEAR(d.fps, kFps, 1e-9);
  ASSERT_EQ(d.frames.size(), static_cast<std::size_t>(kFrames)) << "duration 0.5 s at 12 fps";
  for (int k = 0; k < kFrames; ++k) {
    char name[16];
    std::snprintf(name, sizeof name, "f_%02d.png", k);
    const std::vector<unsigned char> still = pngRgb(dir / name);
    ASSERT_EQ(still.size(), d.frames[k].size());
    EXPECT_GE(psnr(d.frames[k], still), 40.0) << "frame " << k;
    // Frames differ from each other by far more than the encoding error: a frame shifted by
    // one would fail.
    if (k > 0) EXPECT_LT(psnr(d.frames[k], pngRgb(dir / "f_00.png")), 40.0) << "frame " << k;
  }
  // Nothing is left beside the movie: no temporary, no kept frames.
  std::size_t files = 0;
  for (const auto& e : fs::directory_iterator(dir.path()))
    files += e.path().filename().string().starts_with(".") ? 100 : 1;
  EXPECT_EQ(files, 1u + kFrames);
}

TEST(Movie, TwoEncodesAreByteIdenticalForAnyThreadCount) {
  TempDir dir;
  for (const char* threads : {"1", "3"}) {
    const fs::path movie = dir / (std::string("t") + threads + ".mkv");
    const test::RunResult r =
        glyphtrace("render " + quote(kExample) + " -o " + quote(movie.string()) + " --threads " +
                   threads + " " + kMovieArgs);
    ASSERT_EQ(r.code, 0) << r.err;
  }
  const std::string a = readFile(dir / "t1.mkv");
  ASSERT_GT(a.size(), 1000u);
  EXPECT_TRUE(a == readFile(dir / "t3.mkv"));
}

TEST(Movie, OddSizesAndWrongCodecsAreRefusedClearly) {
  TempDir dir;
  test::RunResult r =
      glyphtrace("render " + quote(kExample) + " -o " + quote((dir / "o.mp4").string()) +
                 " --frames 0:1 --width 161 " + "--height 90 --samples 1 --quiet");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("output.width = 161"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("even"), std::string::npos) << r.err;
  r = glyphtrace("render " + quote(kExample) + " -o " + quote((dir / "o.webm").string()) +
                 " --frames 0:1 --width 160 --height 90 --samples 1 --quiet "
                 "--set output.video.codec='\"libx264\"'");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("cannot go into a .webm"), std::string::npos) << r.err;
  r = glyphtrace("render " + quote(kExample) + " -o " + quote((dir / "o.mp4").string()) +
                 " --frames 0:1 --width 160 --height 90 --samples 1 --quiet "
                 "--set output.video.codec='\"nope\"'");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("libx264"), std::string::npos) << "lists what is available: " << r.err;
  EXPECT_EQ(dir.fileCount(), 0u) << "a refused movie leaves nothing";
}

// Killed outright mid-movie, it leaves no movie; --resume renders only what is missing and
// gives the bytes of a movie never interrupted.
TEST(Movie, AKilledMovieResumes) {
  TempDir dir;
  const std::string args =
      "--width 160 --height 90 --samples 8 --quiet --frames 0:11 "
      "--set camera.orbit.degrees_per_second=30";
  const fs::path whole = dir / "whole.mp4";
  ASSERT_EQ(
      glyphtrace("render " + quote(kExample) + " -o " + quote(whole.string()) + " " + args).code,
      0);
  const fs::path movie = dir / "m.mp4";
  const fs::path kept = dir / ".m.mp4.frames";
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    const std::string cmd = std::string(GT_BINARY) + " render " + quote(kExample) + " -o " +
                            quote(movie.string()) + " " + args;
    execl("/bin/sh", "sh", "-c", ("exec " + cmd).c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  const auto keptFrames = [&] {
    std::size_t n = 0;
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(kept, ec))
      n += e.path().extension() == ".png" && !e.path().filename().string().starts_with(".");
    return n;
  };
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  int status = 0;
  bool exited = false;
  while (keptFrames() < 3 && std::chrono::steady_clock::now() < deadline) {
    if (waitpid(pid, &status, WNOHANG) == pid) {
      exited = true;
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  ASSERT_FALSE(exited) << "the movie ended before it could be killed";
  kill(pid, SIGKILL);
  waitpid(pid, &status, 0);
  EXPECT_FALSE(fs::exists(movie));
  const std::size_t before = keptFrames();
  ASSERT_GE(before, 3u);
  ASSERT_LT(before, 12u) << "killed too late to test a resume";
  const test::RunResult r = glyphtrace("render " + quote(kExample) + " -o " +
                                       quote(movie.string()) + " " + args + " --resume");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(readFile(movie) == readFile(whole));
  EXPECT_FALSE(fs::exists(kept));
  EXPECT_EQ(dir.fileCount(), 2u) << "the killed run's temporary was removed";
}

// The writer holds frames that come early and encodes them in order: any arrival order within
// the buffer gives the bytes of the ordered one; past the buffer it says so.
TEST(VideoWriter, ReordersWithinItsBuffer) {
  TempDir dir;
  constexpr int w = 64, h = 48, n = 10;
  std::vector<std::vector<unsigned char>> frames;
  for (int k = 0; k < n; ++k) {
    std::vector<unsigned char> rgb(w * h * 3);
    for (std::size_t i = 0; i < rgb.size(); ++i)
      rgb[i] = static_cast<unsigned char>(i * 7 + k * 31);
    frames.push_back(rgb);
  }
  const scene::VideoSettings settings;
  {
    tracer::VideoWriter ordered(dir / "a.mp4", w, h, settings, 24.0);
    for (int k = 0; k < n; ++k) ordered.add(k, frames[k]);
    ordered.finish();
  }
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::mt19937 rng(5);
  // Shuffled in blocks of 4: never more than 3 frames wait.
  for (int b = 0; b < n; b += 4)
    std::shuffle(order.begin() + b, order.begin() + std::min(n, b + 4), rng);
  {
    tracer::VideoWriter shuffled(dir / "b.mp4", w, h, settings, 24.0, 3);
    for (std::size_t k : order) shuffled.add(k, frames[k]);
    shuffled.finish();
    EXPECT_GT(shuffled.peakBufferedFrames(), 0u);
  }
  EXPECT_TRUE(readFile(dir / "a.mp4") == readFile(dir / "b.mp4"));
  tracer::VideoWriter tight(dir / "c.mp4", w, h, settings, 24.0, 2);
  tight.add(1, frames[1]);
  tight.add(2, frames[2]);
  EXPECT_THROW(tight.add(3, frames[3]), tracer::VideoError);
  EXPECT_THROW(tight.finish(), tracer::VideoError) << "frame 0 never came";
}

// Frame k of a path is the still of the camera and data time the path gives at k.
TEST(Movie, FrameKEqualsTheStillAtItsCameraAndDataTime) {
  scene::Scene base = scene::loadScene(
      kExample, {{"output.width", "96"}, {"output.height", "64"}, {"output.samples", "2"}});
  scene::Scene path = base;
  path.animation.fps = 10.0;
  path.animation.duration = 1.0;
  path.animation.dataTime = glm::dvec2(0.5, 0.9);
  path.camera.keyframes = {
      {.time = 0.0, .position = {-3e3, -7e3, 8e3}, .lookAt = {5.5e3, 3.3e3, 1.9e3}},
      {.time = 0.5, .position = {16e3, -5e3, 9e3}, .lookAt = {5.5e3, 3.3e3, 1.9e3}, .fov = 30.0},
      {.time = 1.0, .position = {14e3, 15e3, 8e3}, .lookAt = {5e3, 3e3, 2e3}}};
  path.camera.orbit.enabled = true;
  path.camera.orbit.degreesPerSecond = 45.0;
  frame::FrameSequence sequence(path);
  constexpr std::int64_t k = 7;
  const scene::AnimationTime at = scene::animationTime(path.animation, k);
  frame::FrameRequest request;
  request.dataTime = at.data;
  request.cameraTime = at.camera;
  const frame::PreparedFrame moving = sequence.prepare(request);
  // The still, built by hand from the pure functions, not from the frame.
  scene::Scene still = base;
  still.camera = scene::cameraAt(path.camera, at.camera);
  still.data.time = *at.data;
  still.data.timestep.reset();
  const frame::PreparedFrame fixed = frame::prepareFrame(still);
  EXPECT_TRUE(moving.resolved.camera == fixed.resolved.camera);
  const tracer::RenderControl control;
  const tracer::RenderResult a = tracer::renderFrame(moving, control);
  const tracer::RenderResult b = tracer::renderFrame(fixed, control);
  std::size_t differing = 0, covered = 0;
  for (int y = 0; y < 64; ++y)
    for (int x = 0; x < 96; ++x) {
      differing += a.film->at(x, y).rgba != b.film->at(x, y).rgba;
      covered += a.film->at(x, y).id != tracer::kBackgroundId;
    }
  EXPECT_EQ(differing, 0u);
  EXPECT_GT(covered, 50u) << "the camera sees the glyphs";
  // And another frame is another picture.
  request.cameraTime = scene::animationTime(path.animation, 2).camera;
  const tracer::RenderResult c = tracer::renderFrame(sequence.prepare(request), control);
  std::size_t changed = 0;
  for (int y = 0; y < 64; ++y)
    for (int x = 0; x < 96; ++x) changed += a.film->at(x, y).rgba != c.film->at(x, y).rgba;
  EXPECT_GT(changed, 100u);
}

// A camera whose look_at defaults to the data's centre is checked once the centre is known: a
// position at the centre, or an up along the view to it, is a SceneError naming the key, not NaN
// rays (Embree aborts on them; found by fuzz_scene_render).
TEST(DefaultCamera, PositionAtTheCentreOrUpAlongTheViewIsASceneError) {
  const std::string data = "[data]\nsource = \"quake\"\ndims = [4, 4, 4]\n";
  const glm::dvec3 centre =
      *frame::prepareFrame(scene::parseScene(data, "c.toml")).resolved.camera.lookAt;
  const auto errorWith = [&](const glm::dvec3& position, const std::string& projection) {
    const std::string text = data + "[camera]\nprojection = \"" + projection + "\"\nposition = [" +
                             std::to_string(position.x) + ", " + std::to_string(position.y) + ", " +
                             std::to_string(position.z) + "]\n";
    try {
      (void)frame::prepareFrame(scene::parseScene(text, "c.toml"));
    } catch (const scene::SceneError& e) {
      return std::pair<std::string, std::string>(e.what(), e.where().key);
    }
    return std::pair<std::string, std::string>();
  };
  for (const char* projection : {"perspective", "orthographic"}) {
    const auto [atCentre, key] = errorWith(centre, projection);
    EXPECT_NE(atCentre.find("is the data's centre"), std::string::npos) << atCentre;
    EXPECT_EQ(key, "camera.position");
    // Straight above the centre with the default up (+z): up is along the view.
    const auto [above, upKey] = errorWith(centre + glm::dvec3(0.0, 0.0, 5000.0), projection);
    EXPECT_NE(above.find("camera.up [0, 0, 1] is parallel"), std::string::npos) << above;
    EXPECT_EQ(upKey, "camera.up");
    // Anywhere else is a camera.
    EXPECT_EQ(errorWith(centre + glm::dvec3(3000.0, -2000.0, 5000.0), projection).first, "");
  }
}
}  // namespace
}  // namespace gt
