/*
** kx_video — libavformat/libavcodec H.264 writer with an encoding thread.
**
** The queue: q slots of w x h RGBA.  The producer (the renderer's thread)
** copies a frame into the slot at tail and counts it in; the encoder thread
** converts the slot at head to yuv420p (swscale), encodes and muxes it, then
** frees the slot.  A failure on the encoder thread is kept (message and io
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
#include <libswscale/swscale.h>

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
    struct SwsContext *sws;
    AVFrame *frame;
    AVPacket *pkt;
    long pts;                     /* frames encoded */
    long pushed;                  /* frames queued */
    /* the queue */
    int nslot;
    unsigned char **slot;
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

static int encode_rgba(kx_video *v, const unsigned char *rgba)
{
    if (av_frame_make_writable(v->frame) < 0) {
        snprintf(v->fail_msg, sizeof v->fail_msg, "%s: out of memory", v->path);
        return -1;
    }
    const uint8_t *src[1] = { rgba };
    int stride[1] = { 4 * v->w };
    sws_scale(v->sws, src, stride, 0, v->h, v->frame->data, v->frame->linesize);
    v->frame->pts = v->pts++;
    return encode(v, v->frame);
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
        unsigned char *s = v->slot[v->head];
        pthread_mutex_unlock(&v->mu);
        int rc = failed ? -1 : encode_rgba(v, s);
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
    if (v->sws) sws_freeContext(v->sws);
    av_frame_free(&v->frame);
    av_packet_free(&v->pkt);
    if (v->slot)
        for (int i = 0; i < v->nslot; i++) free(v->slot[i]);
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
    v->frame = av_frame_alloc();
    v->pkt = av_packet_alloc();
    v->slot = calloc((size_t)v->nslot, sizeof *v->slot);
    if (!v->cc || !v->frame || !v->pkt || !v->slot) {
        snprintf(err, errsz, "%s: out of memory", path);
        release(v);
        return -1;
    }
    for (int i = 0; i < v->nslot; i++)
        if (!(v->slot[i] = malloc((size_t)w * h * 4))) {
            snprintf(err, errsz, "%s: out of memory", path);
            release(v);
            return -1;
        }
    AVCodecContext *c = v->cc;
    c->width = w;
    c->height = h;
    c->pix_fmt = AV_PIX_FMT_YUV420P;
    c->time_base = (AVRational){ 1, fps };
    c->framerate = (AVRational){ fps, 1 };
    c->gop_size = 2 * fps;
    c->color_range = AVCOL_RANGE_MPEG;
    c->colorspace = AVCOL_SPC_SMPTE170M;    /* swscale's default matrix is BT.601 */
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
    v->frame->format = c->pix_fmt;
    v->frame->width = w;
    v->frame->height = h;
    if (av_frame_get_buffer(v->frame, 0) < 0) {
        snprintf(err, errsz, "%s: out of memory", path);
        release(v);
        return -1;
    }
    v->sws = sws_getContext(w, h, AV_PIX_FMT_RGBA, w, h, AV_PIX_FMT_YUV420P,
                            SWS_BILINEAR, NULL, NULL, NULL);
    if (!v->sws) {
        snprintf(err, errsz, "%s: swscale cannot convert RGBA to yuv420p", path);
        release(v);
        return -1;
    }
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
    /* the slot at tail is the producer's until it is counted in */
    memcpy(v->slot[tail], rgba, (size_t)v->w * v->h * 4);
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
