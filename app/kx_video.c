/*
** kx_video — libavformat/libavcodec H.264 writer with an encoding thread.
**
** The queue: q slots, each a yuv420p frame.  The producer (the renderer's
** thread) converts its RGBA frame straight into the slot at tail (BT.601,
** limited range, 2x2 chroma averaging: about a millisecond at 720p, less
** than swscale's generic path cost on the encoder's side and no extra RGBA
** copy) and counts it in; the encoder thread encodes and muxes the slot at
** head (x264 copies its input), then frees the slot.  A failure on the encoder thread is kept (message and io
** flag) and returned by the next push or by close.
**
** Pitfalls (stack notes): each packet gets duration 1 (codec time base)
** before av_packet_rescale_ts, or the last frame has none and the frame
** count comes out one short; AV_CODEC_FLAG_GLOBAL_HEADER when the container
** asks; x264's statistics silenced with av_log_set_level.
*/
#define _POSIX_C_SOURCE 200809L
#include "kx_video.h"

#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/imgutils.h>
#include <libavutil/opt.h>

#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

struct kx_video {
    int w, h, fps;
    char path[1024], tmp[1100];
    AVFormatContext *oc;
    AVCodecContext *cc;
    AVStream *st;

    AVPacket *pkt;
    long pts;                     /* frames encoded */
    long pushed;                  /* frames queued */
    /* the queue */
    int nslot;
    AVFrame **slot;
    int head, count;
    int closing, failed, fail_io;
    char fail_msg[1400];
    pthread_mutex_t mu;
    pthread_cond_t not_empty, not_full;
    pthread_t thread;
    int thread_started;
    int file_open;
};

static void averr(char *buf, size_t n, int e)
{
    if (av_strerror(e, buf, n) < 0) snprintf(buf, n, "error %d", e);
}

/* Sends a frame (NULL: flush) and writes the packets that come out.
** Returns 0, or -1 with the reason in v->fail_msg. */
static int encode(kx_video *v, AVFrame *f)
{
    char e[128];
    int rc = avcodec_send_frame(v->cc, f);
    if (rc < 0) {
        averr(e, sizeof e, rc);
        snprintf(v->fail_msg, sizeof v->fail_msg, "%s: encoding failed: %s", v->path, e);
        return -1;
    }
    for (;;) {
        rc = avcodec_receive_packet(v->cc, v->pkt);
        if (rc == AVERROR(EAGAIN) || rc == AVERROR_EOF) return 0;
        if (rc < 0) {
            averr(e, sizeof e, rc);
            snprintf(v->fail_msg, sizeof v->fail_msg, "%s: encoding failed: %s", v->path, e);
            return -1;
        }
        v->pkt->duration = 1;
        v->pkt->stream_index = v->st->index;
        av_packet_rescale_ts(v->pkt, v->cc->time_base, v->st->time_base);
        rc = av_interleaved_write_frame(v->oc, v->pkt);
        av_packet_unref(v->pkt);
        if (rc < 0) {
            averr(e, sizeof e, rc);
            snprintf(v->fail_msg, sizeof v->fail_msg, "%s: writing failed: %s", v->path, e);
            v->fail_io = 1;
            return -1;
        }
    }
}

/*
** RGBA (top row first) to yuv420p, BT.601 limited range: the matrix
** swscale and players assume for an untagged or SMPTE 170M stream.
*/
#if defined(__GNUC__) && !defined(__clang__)
/* the row loops vectorise (2x at -O2 without this, measured) */
#define KX_VECTORISE __attribute__((optimize("tree-vectorize", "vect-cost-model=dynamic")))
#else
#define KX_VECTORISE
#endif

KX_VECTORISE
static void y_row(const unsigned char *restrict p, uint8_t *restrict y, int w)
{
    for (int x = 0; x < w; x++)
        y[x] = (uint8_t)(((66 * p[4 * x] + 129 * p[4 * x + 1] + 25 * p[4 * x + 2] + 128) >> 8)
                         + 16);
}

/* Chroma of two rows: each 2x2 block's mean. */
KX_VECTORISE
static void uv_row(const unsigned char *restrict a, const unsigned char *restrict b,
                   uint8_t *restrict u, uint8_t *restrict v, int w2)
{
    for (int x = 0; x < w2; x++) {
        int R = a[8 * x] + a[8 * x + 4] + b[8 * x] + b[8 * x + 4];       /* 4x the mean */
        int G = a[8 * x + 1] + a[8 * x + 5] + b[8 * x + 1] + b[8 * x + 5];
        int B = a[8 * x + 2] + a[8 * x + 6] + b[8 * x + 2] + b[8 * x + 6];
        u[x] = (uint8_t)(((-38 * R - 74 * G + 112 * B + 512) >> 10) + 128);
        v[x] = (uint8_t)(((112 * R - 94 * G - 18 * B + 512) >> 10) + 128);
    }
}

static void rgba_to_yuv420p(const unsigned char *rgba, int w, int h, AVFrame *f)
{
    for (int y = 0; y < h; y += 2) {
        const unsigned char *r0 = rgba + (size_t)y * w * 4, *r1 = r0 + (size_t)w * 4;
        y_row(r0, f->data[0] + (size_t)y * f->linesize[0], w);
        y_row(r1, f->data[0] + (size_t)(y + 1) * f->linesize[0], w);
        uv_row(r0, r1, f->data[1] + (size_t)(y / 2) * f->linesize[1],
               f->data[2] + (size_t)(y / 2) * f->linesize[2], w / 2);
    }
}

static void *encoder_main(void *arg)
{
    kx_video *v = arg;
    for (;;) {
        pthread_mutex_lock(&v->mu);
        while (v->count == 0 && !v->closing) pthread_cond_wait(&v->not_empty, &v->mu);
        if (v->count == 0) {                 /* closing and drained */
            pthread_mutex_unlock(&v->mu);
            break;
        }
        int failed = v->failed;
        AVFrame *f = v->slot[v->head];
        pthread_mutex_unlock(&v->mu);
        int rc = -1;
        if (!failed) {
            f->pts = v->pts++;
            rc = encode(v, f);
        }
        pthread_mutex_lock(&v->mu);
        if (rc != 0) v->failed = 1;
        v->head = (v->head + 1) % v->nslot;
        v->count--;
        pthread_cond_signal(&v->not_full);
        pthread_mutex_unlock(&v->mu);
    }
    return NULL;
}

static void release(kx_video *v)
{
    if (v->cc) avcodec_free_context(&v->cc);
    if (v->oc) {
        if (v->file_open) avio_closep(&v->oc->pb);
        avformat_free_context(v->oc);
    }
    if (v->file_open) remove(v->tmp);
    av_packet_free(&v->pkt);
    if (v->slot)
        for (int i = 0; i < v->nslot; i++) av_frame_free(&v->slot[i]);
    free(v->slot);
    pthread_mutex_destroy(&v->mu);
    pthread_cond_destroy(&v->not_empty);
    pthread_cond_destroy(&v->not_full);
    free(v);
}

int kx_video_open(const char *path, int w, int h, int fps, const kx_video_opts *opts,
                  kx_video **out, int *io, char *err, size_t errsz)
{
    char e[128];
    *out = NULL;
    *io = 0;
    if (w < 16 || h < 16 || (w | h) & 1 || fps < 1 || fps > 240) {
        snprintf(err, errsz, "%s: bad video format %dx%d at %d fps", path, w, h, fps);
        return -1;
    }
    av_log_set_level(AV_LOG_WARNING);
    kx_video *v = calloc(1, sizeof *v);
    if (!v) { snprintf(err, errsz, "%s: out of memory", path); return -1; }
    pthread_mutex_init(&v->mu, NULL);
    pthread_cond_init(&v->not_empty, NULL);
    pthread_cond_init(&v->not_full, NULL);
    v->w = w;
    v->h = h;
    v->fps = fps;
    if (snprintf(v->path, sizeof v->path, "%s", path) >= (int)sizeof v->path) {
        snprintf(err, errsz, "%.100s...: path too long", path);
        release(v);
        return -1;
    }
    snprintf(v->tmp, sizeof v->tmp, "%s.part%ld", path, (long)getpid());
    const char *preset = opts && opts->preset ? opts->preset : "veryfast";
    int crf = opts && opts->crf > 0 ? opts->crf : 23;
    v->nslot = opts && opts->queue > 0 ? opts->queue : 4;

    /* The container from the file name; MP4 when the name says nothing. */
    int rc = avformat_alloc_output_context2(&v->oc, NULL, NULL, path);
    if (rc < 0 || !v->oc) rc = avformat_alloc_output_context2(&v->oc, NULL, "mp4", path);
    if (rc < 0 || !v->oc) {
        snprintf(err, errsz, "%s: no MP4 muxer in this FFmpeg", path);
        release(v);
        return -1;
    }
    const AVCodec *codec = avcodec_find_encoder_by_name("libx264");
    if (!codec) {
        snprintf(err, errsz, "%s: this FFmpeg has no libx264 encoder", path);
        release(v);
        return -1;
    }
    v->cc = avcodec_alloc_context3(codec);
    v->pkt = av_packet_alloc();
    v->slot = calloc((size_t)v->nslot, sizeof *v->slot);
    if (!v->cc || !v->pkt || !v->slot) {
        snprintf(err, errsz, "%s: out of memory", path);
        release(v);
        return -1;
    }
    for (int i = 0; i < v->nslot; i++) {
        AVFrame *f = v->slot[i] = av_frame_alloc();
        if (f) {
            f->format = AV_PIX_FMT_YUV420P;
            f->width = w;
            f->height = h;
        }
        if (!f || av_frame_get_buffer(f, 0) < 0) {
            snprintf(err, errsz, "%s: out of memory", path);
            release(v);
            return -1;
        }
    }
    AVCodecContext *c = v->cc;
    c->width = w;
    c->height = h;
    c->pix_fmt = AV_PIX_FMT_YUV420P;
    c->time_base = (AVRational){ 1, fps };
    c->framerate = (AVRational){ fps, 1 };
    c->gop_size = 2 * fps;
    c->color_range = AVCOL_RANGE_MPEG;
    c->colorspace = AVCOL_SPC_SMPTE170M;    /* rgba_to_yuv420p's matrix, BT.601 */
    if (v->oc->oformat->flags & AVFMT_GLOBALHEADER) c->flags |= AV_CODEC_FLAG_GLOBAL_HEADER;
    char crfs[16];
    snprintf(crfs, sizeof crfs, "%d", crf);
    if (av_opt_set(c->priv_data, "preset", preset, 0) < 0 ||
        av_opt_set(c->priv_data, "crf", crfs, 0) < 0) {
        snprintf(err, errsz, "%s: libx264 refused preset '%s' or crf %d", path, preset, crf);
        release(v);
        return -1;
    }
    if ((rc = avcodec_open2(c, codec, NULL)) < 0) {
        averr(e, sizeof e, rc);
        snprintf(err, errsz, "%s: cannot start libx264: %s", path, e);
        release(v);
        return -1;
    }
    v->st = avformat_new_stream(v->oc, NULL);
    if (!v->st || avcodec_parameters_from_context(v->st->codecpar, c) < 0) {
        snprintf(err, errsz, "%s: out of memory", path);
        release(v);
        return -1;
    }
    v->st->time_base = c->time_base;
    v->st->avg_frame_rate = c->framerate;
    if ((rc = avio_open(&v->oc->pb, v->tmp, AVIO_FLAG_WRITE)) < 0) {
        averr(e, sizeof e, rc);
        snprintf(err, errsz, "%s: cannot create: %s", path, e);
        *io = 1;
        release(v);
        return -1;
    }
    v->file_open = 1;
    if ((rc = avformat_write_header(v->oc, NULL)) < 0) {
        averr(e, sizeof e, rc);
        snprintf(err, errsz, "%s: writing the header failed: %s", path, e);
        *io = 1;
        release(v);
        return -1;
    }
    if (pthread_create(&v->thread, NULL, encoder_main, v) != 0) {
        snprintf(err, errsz, "%s: cannot start the encoding thread", path);
        release(v);
        return -1;
    }
    v->thread_started = 1;
    *out = v;
    return 0;
}

int kx_video_push(kx_video *v, const unsigned char *rgba, int *io, char *err,
                  size_t errsz)
{
    *io = 0;
    pthread_mutex_lock(&v->mu);
    while (v->count == v->nslot && !v->failed) pthread_cond_wait(&v->not_full, &v->mu);
    if (v->failed) {
        *io = v->fail_io;
        snprintf(err, errsz, "%s", v->fail_msg);
        pthread_mutex_unlock(&v->mu);
        return -1;
    }
    int tail = (v->head + v->count) % v->nslot;
    pthread_mutex_unlock(&v->mu);
    /* the slot at tail is the producer's until it is counted in; x264 has
    ** copied what it was given, but check that nothing still holds it */
    AVFrame *f = v->slot[tail];
    if (!av_frame_is_writable(f) && av_frame_make_writable(f) < 0) {
        snprintf(err, errsz, "%s: out of memory", v->path);
        return -1;
    }
    rgba_to_yuv420p(rgba, v->w, v->h, f);
    pthread_mutex_lock(&v->mu);
    v->count++;
    v->pushed++;
    pthread_cond_signal(&v->not_empty);
    pthread_mutex_unlock(&v->mu);
    return 0;
}

static void stop_thread(kx_video *v)
{
    if (!v->thread_started) return;
    pthread_mutex_lock(&v->mu);
    v->closing = 1;
    pthread_cond_signal(&v->not_empty);
    pthread_mutex_unlock(&v->mu);
    pthread_join(v->thread, NULL);
    v->thread_started = 0;
}

int kx_video_close(kx_video *v, int *io, char *err, size_t errsz)
{
    char e[128];
    *io = 0;
    stop_thread(v);
    int rc = v->failed ? -1 : encode(v, NULL);
    if (rc != 0) {
        *io = v->fail_io;
        snprintf(err, errsz, "%s", v->fail_msg);
        release(v);
        return -1;
    }
    if ((rc = av_write_trailer(v->oc)) < 0) {
        averr(e, sizeof e, rc);
        snprintf(err, errsz, "%s: finishing the file failed: %s", v->path, e);
        *io = 1;
        release(v);
        return -1;
    }
    rc = avio_closep(&v->oc->pb);
    if (rc < 0) {
        averr(e, sizeof e, rc);
        v->file_open = 0;
        remove(v->tmp);
        snprintf(err, errsz, "%s: closing the file failed: %s", v->path, e);
        *io = 1;
        release(v);
        return -1;
    }
    if (rename(v->tmp, v->path) != 0) {
        snprintf(err, errsz, "%s: cannot rename into place", v->path);
        v->file_open = 0;
        remove(v->tmp);
        *io = 1;
        release(v);
        return -1;
    }
    v->file_open = 0;
    release(v);
    return 0;
}

void kx_video_abort(kx_video *v)
{
    if (!v) return;
    pthread_mutex_lock(&v->mu);
    v->failed = 1;                 /* the encoder thread drops what is queued */
    pthread_mutex_unlock(&v->mu);
    stop_thread(v);
    release(v);
}

long kx_video_frames(const kx_video *v) { return v->pushed; }
