#include "server/replay/mp4_encoder.h"

#include <stdexcept>

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/imgutils.h>
#include <libavutil/opt.h>
#include <libswscale/swscale.h>
}

namespace gnbench {

struct Mp4Encoder::State {
  AVFormatContext* format = nullptr;
  AVCodecContext* codec = nullptr;
  AVStream* stream = nullptr;
  AVFrame* frame = nullptr;
  AVPacket* packet = nullptr;
  SwsContext* sws = nullptr;
  int width = 0, height = 0;
  ~State() {
    sws_freeContext(sws);
    av_packet_free(&packet);
    av_frame_free(&frame);
    avcodec_free_context(&codec);
    if (format) {
      if (format->pb) avio_closep(&format->pb);
      avformat_free_context(format);
    }
  }
};

namespace {

std::string AvError(int code) {
  char text[AV_ERROR_MAX_STRING_SIZE] = {};
  av_strerror(code, text, sizeof(text));
  return text;
}

}  // namespace

Mp4Encoder::Mp4Encoder(const std::string& path, int width, int height, double fps)
    : s_(std::make_unique<State>()), path_(path) {
  av_log_set_level(AV_LOG_ERROR);  // libx264's statistics are no user's business
  const auto fail = [&](const std::string& what, int code) {
    throw std::runtime_error(path + ": " + what + (code ? ": " + AvError(code) : std::string()));
  };
  if (width <= 0 || height <= 0 || width % 2 || height % 2 || !(fps > 0))
    fail("a film needs an even width and height and a positive frame rate", 0);
  s_->width = width;
  s_->height = height;
  if (int e = avformat_alloc_output_context2(&s_->format, nullptr, "mp4", path.c_str()); e < 0)
    fail("cannot make an mp4 file", e);
  const AVCodec* h264 = avcodec_find_encoder_by_name("libx264");
  if (!h264) h264 = avcodec_find_encoder(AV_CODEC_ID_H264);
  if (!h264) fail("this FFmpeg has no H.264 encoder", 0);
  s_->codec = avcodec_alloc_context3(h264);
  AVCodecContext* c = s_->codec;
  c->width = width;
  c->height = height;
  c->framerate = av_d2q(fps, 1 << 16);
  c->time_base = av_inv_q(c->framerate);
  c->pix_fmt = AV_PIX_FMT_YUV420P;
  c->gop_size = 50;
  c->thread_count = 1;  // the evaluation's workers hold the other cores
  av_opt_set(c->priv_data, "preset", "ultrafast", 0);
  av_opt_set(c->priv_data, "crf", "30", 0);
  if (s_->format->oformat->flags & AVFMT_GLOBALHEADER) c->flags |= AV_CODEC_FLAG_GLOBAL_HEADER;
  if (int e = avcodec_open2(c, h264, nullptr); e < 0) fail("cannot open the H.264 encoder", e);
  s_->stream = avformat_new_stream(s_->format, nullptr);
  if (!s_->stream) fail("cannot add a video stream", 0);
  s_->stream->time_base = c->time_base;
  s_->stream->avg_frame_rate = c->framerate;
  avcodec_parameters_from_context(s_->stream->codecpar, c);
  if (int e = avio_open(&s_->format->pb, path.c_str(), AVIO_FLAG_WRITE); e < 0)
    fail("cannot write", e);
  if (int e = avformat_write_header(s_->format, nullptr); e < 0) fail("cannot write the header", e);
  s_->frame = av_frame_alloc();
  s_->frame->format = c->pix_fmt;
  s_->frame->width = width;
  s_->frame->height = height;
  if (int e = av_frame_get_buffer(s_->frame, 0); e < 0) fail("cannot allocate a frame", e);
  s_->packet = av_packet_alloc();
  s_->sws = sws_getContext(width, height, AV_PIX_FMT_BGRA, width, height, AV_PIX_FMT_YUV420P,
                           SWS_POINT, nullptr, nullptr, nullptr);
  if (!s_->sws) fail("cannot convert BGRA to YUV 4:2:0", 0);
}

Mp4Encoder::~Mp4Encoder() {
  if (!finished_) {
    try {
      Finish();
    } catch (const std::exception&) {
    }
  }
}

void Mp4Encoder::Add(const uint8_t* bgra, int stride) {
  if (int e = av_frame_make_writable(s_->frame); e < 0)
    throw std::runtime_error(path_ + ": frame: " + AvError(e));
  const uint8_t* src[1] = {bgra};
  const int src_stride[1] = {stride};
  sws_scale(s_->sws, src, src_stride, 0, s_->height, s_->frame->data, s_->frame->linesize);
  s_->frame->pts = frames_++;
  if (int e = avcodec_send_frame(s_->codec, s_->frame); e < 0)
    throw std::runtime_error(path_ + ": encoding frame " + std::to_string(frames_) + ": " +
                             AvError(e));
  Drain(false);
}

void Mp4Encoder::Drain(bool flush) {
  if (flush) avcodec_send_frame(s_->codec, nullptr);
  for (;;) {
    const int e = avcodec_receive_packet(s_->codec, s_->packet);
    if (e == AVERROR(EAGAIN) || e == AVERROR_EOF) return;
    if (e < 0) throw std::runtime_error(path_ + ": encoding: " + AvError(e));
    av_packet_rescale_ts(s_->packet, s_->codec->time_base, s_->stream->time_base);
    s_->packet->stream_index = s_->stream->index;
    if (int w = av_interleaved_write_frame(s_->format, s_->packet); w < 0)
      throw std::runtime_error(path_ + ": writing: " + AvError(w));
  }
}

void Mp4Encoder::Finish() {
  if (finished_) return;
  finished_ = true;
  Drain(true);
  if (int e = av_write_trailer(s_->format); e < 0)
    throw std::runtime_error(path_ + ": writing the index: " + AvError(e));
  if (int e = avio_closep(&s_->format->pb); e < 0)
    throw std::runtime_error(path_ + ": closing: " + AvError(e));
}

}  // namespace gnbench
