#include "tracer/video_writer.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <system_error>

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/opt.h>
#include <libswscale/swscale.h>
}

#include "scene/output_file.h"

namespace gt::tracer {
namespace fs = std::filesystem;
namespace {

// The encoders worth naming in a message, in the order we would suggest them.
constexpr std::array<const char*, 8> kKnownEncoders = {
    "libx264", "libx265", "libvpx-vp9", "libvpx", "libaom-av1", "libsvtav1", "mpeg4", "ffv1"};
// x264's and x265's CRF scale ends here (VP9's and AV1's at 63, the schema's limit).
constexpr int kMaxCrfH26x = 51;

std::string lowercase(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

std::string averror(int code) {
  std::array<char, AV_ERROR_MAX_STRING_SIZE> buf{};
  av_strerror(code, buf.data(), buf.size());
  return buf.data();
}

}  // namespace

bool isMovieFile(const fs::path& path) {
  const std::string ext = lowercase(path.extension().string());
  return ext == ".mp4" || ext == ".mkv" || ext == ".webm";
}

std::string resolveVideoCodec(const fs::path& path, const std::string& codec) {
  if (codec != "auto") return codec;
  return lowercase(path.extension().string()) == ".webm" ? "libvpx-vp9" : "libx264";
}

std::string availableVideoEncoders() {
  std::string out;
  for (const char* name : kKnownEncoders)
    if (avcodec_find_encoder_by_name(name) != nullptr)
      out += (out.empty() ? "" : ", ") + std::string(name);
  return out.empty() ? "none of " + std::to_string(kKnownEncoders.size()) + " usual encoders" : out;
}

struct VideoWriter::State {
  fs::path path, temporary;
  int width = 0, height = 0;
  std::string codecName;
  AVPixelFormat pixelFormat = AV_PIX_FMT_YUV420P;
  std::size_t bufferFrames = 0;
  AVFormatContext* format = nullptr;
  AVCodecContext* codec = nullptr;
  AVStream* stream = nullptr;
  SwsContext* scaler = nullptr;
  AVFrame* frame = nullptr;
  AVPacket* packet = nullptr;
  std::map<std::size_t, std::vector<unsigned char>> waiting;  // frames ahead of their turn
  std::size_t next = 0;                                       // the frame the encoder needs
  std::size_t peak = 0;
  bool finished = false;

  ~State() {
    sws_freeContext(scaler);
    av_frame_free(&frame);
    av_packet_free(&packet);
    avcodec_free_context(&codec);
    if (format != nullptr) {
      if (format->pb != nullptr) avio_closep(&format->pb);
      avformat_free_context(format);
    }
    if (!finished && !temporary.empty()) {
      std::error_code ec;
      fs::remove(temporary, ec);
    }
  }

  // Sends `f` (nullptr: the end) and writes every packet the encoder has ready.
  void encode(const AVFrame* f) {
    int rc = avcodec_send_frame(codec, f);
    if (rc < 0) throw VideoError(path.string() + ": the encoder refused a frame: " + averror(rc));
    while (true) {
      rc = avcodec_receive_packet(codec, packet);
      if (rc == AVERROR(EAGAIN) || rc == AVERROR_EOF) return;
      if (rc < 0) throw VideoError(path.string() + ": encoding failed: " + averror(rc));
      av_packet_rescale_ts(packet, codec->time_base, stream->time_base);
      packet->stream_index = stream->index;
      rc = av_interleaved_write_frame(format, packet);
      if (rc < 0) throw scene::OutputError(path.string() + ": cannot write: " + averror(rc));
    }
  }

  void encodeRgb(const std::vector<unsigned char>& rgb) {
    int rc = av_frame_make_writable(frame);
    if (rc < 0) throw VideoError("video frame: " + averror(rc));
    const std::array<const std::uint8_t*, 1> src = {rgb.data()};
    const std::array<int, 1> stride = {3 * width};
    sws_scale(scaler, src.data(), stride.data(), 0, height, frame->data, frame->linesize);
    frame->pts = static_cast<std::int64_t>(next);
    encode(frame);
  }
};

VideoWriter::VideoWriter(const fs::path& path, int width, int height,
                         const scene::VideoSettings& settings, double fps, std::size_t bufferFrames)
    : state_(std::make_unique<State>()) {
  State& s = *state_;
  av_log_set_level(AV_LOG_ERROR);  // x264's statistics are not ours to print
  s.path = path;
  s.width = width;
  s.height = height;
  s.bufferFrames = bufferFrames;
  s.codecName = resolveVideoCodec(path, settings.codec);
  const bool half = settings.pixelFormat == "yuv420p";
  if (!half && settings.pixelFormat != "yuv444p")
    throw VideoError("output.video.pixel_format = \"" + settings.pixelFormat +
                     "\"; allowed: \"yuv420p\", \"yuv444p\"");
  s.pixelFormat = half ? AV_PIX_FMT_YUV420P : AV_PIX_FMT_YUV444P;
  // Refused rather than padded: a padded frame would no longer be the still of its camera, and
  // the odd row or column the encoder would invent is the user's choice to make.
  if (half && (width % 2 != 0 || height % 2 != 0))
    throw VideoError(
        "output.width = " + std::to_string(width) + ", output.height = " + std::to_string(height) +
        ": a movie's 4:2:0 chroma halves both sides, so both must be even; allowed: "
        "even output.width and output.height (e.g. " +
        std::to_string(width + width % 2) + "x" + std::to_string(height + height % 2) + ")");
  const AVCodec* encoder = avcodec_find_encoder_by_name(s.codecName.c_str());
  if (encoder == nullptr || encoder->type != AVMEDIA_TYPE_VIDEO)
    throw VideoError("output.video.codec = \"" + s.codecName +
                     "\": this libavcodec has no such video encoder; allowed: \"auto\", " +
                     availableVideoEncoders());
  const bool h26x = s.codecName == "libx264" || s.codecName == "libx265";
  if (h26x && settings.crf > kMaxCrfH26x)
    throw VideoError("output.video.crf = " + std::to_string(settings.crf) + ": " + s.codecName +
                     " takes 0 to " + std::to_string(kMaxCrfH26x));

  s.temporary = scene::temporaryPathFor(path);
  // The container from the real name (the temporary keeps its extension, but say it plainly).
  int rc = avformat_alloc_output_context2(&s.format, nullptr, nullptr, path.c_str());
  if (rc < 0 || s.format == nullptr)
    throw VideoError(path.string() + ": no container for this extension: " + averror(rc));
  if (avformat_query_codec(s.format->oformat, encoder->id, FF_COMPLIANCE_NORMAL) != 1)
    throw VideoError("output.video.codec = \"" + s.codecName + "\" cannot go into a " +
                     path.extension().string() +
                     " file; allowed for .webm: libvpx-vp9, libvpx, libaom-av1; .mp4 and .mkv "
                     "take libx264 and the rest");
  s.format->flags |= AVFMT_FLAG_BITEXACT;

  s.codec = avcodec_alloc_context3(encoder);
  s.codec->width = width;
  s.codec->height = height;
  s.codec->pix_fmt = s.pixelFormat;
  // Frame k at pts k: the time base is the frame period, as an exact rational where it can be.
  const AVRational rate = av_d2q(fps, 1 << 20);
  s.codec->time_base = av_inv_q(rate);
  s.codec->framerate = rate;
  s.codec->thread_count = 1;  // sliced or frame threads change the bitstream with the core count
  s.codec->flags |= AV_CODEC_FLAG_BITEXACT;
  // Tag what the scaler produces: BT.709 matrix, limited range; the frames are sRGB.
  s.codec->colorspace = AVCOL_SPC_BT709;
  s.codec->color_primaries = AVCOL_PRI_BT709;
  s.codec->color_trc = AVCOL_TRC_IEC61966_2_1;
  s.codec->color_range = AVCOL_RANGE_MPEG;
  if ((s.format->oformat->flags & AVFMT_GLOBALHEADER) != 0)
    s.codec->flags |= AV_CODEC_FLAG_GLOBAL_HEADER;
  AVDictionary* options = nullptr;
  av_dict_set_int(&options, "crf", settings.crf, 0);
  if (s.codecName == "libvpx-vp9" || s.codecName == "libvpx") av_dict_set(&options, "b", "0", 0);
  rc = avcodec_open2(s.codec, encoder, &options);
  av_dict_free(&options);
  if (rc < 0)
    throw VideoError(path.string() + ": cannot open the " + s.codecName +
                     " encoder: " + averror(rc));

  s.stream = avformat_new_stream(s.format, nullptr);
  s.stream->time_base = s.codec->time_base;
  s.stream->avg_frame_rate = rate;
  avcodec_parameters_from_context(s.stream->codecpar, s.codec);
  rc = avio_open(&s.format->pb, s.temporary.c_str(), AVIO_FLAG_WRITE);
  if (rc < 0)
    throw scene::OutputError(s.temporary.string() + ": cannot open for writing: " + averror(rc));
  rc = avformat_write_header(s.format, nullptr);
  if (rc < 0) throw VideoError(path.string() + ": cannot write the header: " + averror(rc));

  s.scaler =
      sws_getContext(width, height, AV_PIX_FMT_RGB24, width, height, s.pixelFormat,
                     SWS_BICUBIC | SWS_ACCURATE_RND | SWS_BITEXACT, nullptr, nullptr, nullptr);
  if (s.scaler == nullptr) throw VideoError("cannot convert RGB to " + settings.pixelFormat);
  const int* bt709 = sws_getCoefficients(SWS_CS_ITU709);
  sws_setColorspaceDetails(s.scaler, bt709, /*srcRange=*/1, bt709, /*dstRange=*/0, 0, 1 << 16,
                           1 << 16);
  s.frame = av_frame_alloc();
  s.frame->format = s.pixelFormat;
  s.frame->width = width;
  s.frame->height = height;
  if (av_frame_get_buffer(s.frame, 0) < 0) throw VideoError("cannot allocate a video frame");
  s.packet = av_packet_alloc();
}

VideoWriter::~VideoWriter() = default;

void VideoWriter::add(std::size_t index, std::vector<unsigned char> rgb) {
  State& s = *state_;
  const std::size_t bytes = static_cast<std::size_t>(s.width) * s.height * 3;
  if (rgb.size() != bytes)
    throw VideoError("video frame " + std::to_string(index) + ": " + std::to_string(rgb.size()) +
                     " bytes, expected " + std::to_string(bytes));
  if (index < s.next || s.waiting.contains(index))
    throw VideoError("video frame " + std::to_string(index) + " was given twice");
  if (index != s.next) {
    if (s.waiting.size() >= s.bufferFrames)
      throw VideoError("video frame " + std::to_string(index) + " arrived while " +
                       std::to_string(s.waiting.size()) + " frames wait for frame " +
                       std::to_string(s.next) + "; the buffer holds " +
                       std::to_string(s.bufferFrames));
    s.waiting.emplace(index, std::move(rgb));
    s.peak = std::max(s.peak, s.waiting.size());
    return;
  }
  s.encodeRgb(rgb);
  ++s.next;
  for (auto it = s.waiting.find(s.next); it != s.waiting.end(); it = s.waiting.find(s.next)) {
    s.encodeRgb(it->second);
    s.waiting.erase(it);
    ++s.next;
  }
}

void VideoWriter::finish() {
  State& s = *state_;
  if (!s.waiting.empty())
    throw VideoError("video: frame " + std::to_string(s.next) + " never came (" +
                     std::to_string(s.waiting.size()) + " later frames wait for it)");
  s.encode(nullptr);
  int rc = av_write_trailer(s.format);
  if (rc < 0) throw scene::OutputError(s.path.string() + ": cannot write: " + averror(rc));
  rc = avio_closep(&s.format->pb);
  if (rc < 0) throw scene::OutputError(s.path.string() + ": cannot write: " + averror(rc));
  std::error_code ec;
  fs::rename(s.temporary, s.path, ec);
  if (ec)
    throw scene::OutputError(s.path.string() +
                             ": cannot move the finished movie into place: " + ec.message());
  s.finished = true;
}

const std::string& VideoWriter::codec() const {
  return state_->codecName;
}
std::size_t VideoWriter::framesEncoded() const {
  return state_->next;
}
std::size_t VideoWriter::peakBufferedFrames() const {
  return state_->peak;
}

}  // namespace gt::tracer
