/*
** kx_video — libavformat/libavcodec H.264 writer with an encoding thread.
**
** The queue: q slots, each a yuv420p frame.  The producer (the renderer's
** thread) converts its RGBA frame straight into the slot at tail (BT.601,
** limited range, 2x2 chroma averaging: about a millisecond at 720p, less
** than swscale's generic path cost on the encoder's side and no extra RGBA
** copy) and counts it in; the encoder thread encodes and muxes the slot at
** head (x264 copies its input), then frees the slot.  A failure on the encoder thread is kept (message and
** status) and returned by the next push or by close.
**
** Pitfalls (stack notes): each packet gets duration 1 (codec time base)
** before av_packet_rescale_ts, or the last frame has none and the frame
** count comes out one short; AV_CODEC_FLAG_GLOBAL_HEADER when the container
** asks; x264's statistics silenced with av_log_set_level.
*/
#define _POSIX_C_SOURCE 200809L
#include "kx_video.h"
#include "kx_base.h"
#include "kx_bounds.h"
#include "kx_file.h"
#include "kx_path.h"

#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/imgutils.h>
#include <libavutil/opt.h>

#include <dlfcn.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

/*
** FFmpeg is loaded at the first video, not linked: Debian's libavcodec
** pulls in libjxl and libhwy, whose start-up code executes RDTSCP, which
** valgrind 3.19 cannot run, so linking it would stop every kneexo command
** under memcheck.  The sonames follow the headers' major versions, so the
** ABI is the one compiled against.
*/
#define KX_AV_FUNCS(X) \
    X(avutil, av_strerror) \
    X(avutil, av_log_set_level) \
    X(avutil, av_opt_set) \
    X(avutil, av_frame_alloc) \
    X(avutil, av_frame_free) \
    X(avutil, av_buffer_create) \
    X(avutil, av_buffer_ref) \
    X(avutil, av_buffer_unref) \
    X(avutil, av_buffer_get_ref_count) \
    X(avutil, av_get_pix_fmt_name) \
    X(avcodec, avcodec_send_frame) \
    X(avcodec, avcodec_receive_packet) \
    X(avcodec, av_packet_rescale_ts) \
    X(avcodec, av_packet_unref) \
    X(avcodec, av_packet_alloc) \
    X(avcodec, av_packet_free) \
    X(avcodec, avcodec_free_context) \
    X(avcodec, avcodec_find_encoder_by_name) \
    X(avcodec, avcodec_alloc_context3) \
    X(avcodec, avcodec_open2) \
    X(avcodec, avcodec_parameters_from_context) \
    X(avcodec, avcodec_get_name) \
    X(avformat, av_interleaved_write_frame) \
    X(avformat, av_write_trailer) \
    X(avformat, avio_closep) \
    X(avformat, avio_open) \
    X(avformat, avformat_free_context) \
    X(avformat, avformat_alloc_output_context2) \
    X(avformat, avformat_new_stream) \
    X(avformat, avformat_write_header) \
    X(avformat, avformat_open_input) \
    X(avformat, avformat_find_stream_info) \
    X(avformat, av_read_frame) \
    X(avformat, avformat_close_input)

enum { LIB_avutil, LIB_avcodec, LIB_avformat, NLIB };

static struct {
#define X(lib, f) __typeof__(&f) f;
    KX_AV_FUNCS(X)
#undef X
} av;

static pthread_once_t av_once = PTHREAD_ONCE_INIT;
static char av_failure[512];      /* empty: loaded */

static void av_load(void)
{
    static const char *const base[NLIB] = { "libavutil", "libavcodec", "libavformat" };
    const int major[NLIB] = { LIBAVUTIL_VERSION_MAJOR, LIBAVCODEC_VERSION_MAJOR,
                              LIBAVFORMAT_VERSION_MAJOR };
    void *h[NLIB];
    for (int i = 0; i < NLIB; i++) {
        char name[64];
        snprintf(name, sizeof name, "%s.so.%d", base[i], major[i]);
        if (!(h[i] = dlopen(name, RTLD_NOW | RTLD_LOCAL))) {
            snprintf(av_failure, sizeof av_failure, "cannot load %s (Debian packages "
                     "libavcodec-dev libavformat-dev): %s", name, dlerror());
            return;
        }
    }
#define X(lib, f) \
    if (!(*(void **)&av.f = dlsym(h[LIB_##lib], #f))) { \
        snprintf(av_failure, sizeof av_failure, "%s.so.%d has no %s", base[LIB_##lib], \
                 major[LIB_##lib], #f); \
        return; \
    }
    KX_AV_FUNCS(X)
#undef X
}

/* Returns 0 when FFmpeg is loaded, else -1 with the reason in err. */
static int av_ready(const char *path, char *err, size_t errsz)
{
    pthread_once(&av_once, av_load);
    if (!av_failure[0]) return 0;
    snprintf(err, errsz, "%s: %s", path, av_failure);
    return -1;
}

struct kx_video {
    int w, h, fps;
    char path[KX_PATH_MAX];
    char preset[32];
    int crf;
    kx_file_replace out;          /* the temporary beside path (kx_file.h) */
    char out_proc[64];            /* /proc/self/fd/N: FFmpeg opens it by this name */
    /* the encoder thread's, from its start on */
    AVFormatContext *oc;
    AVCodecContext *cc;
    AVStream *st;
    AVPacket *pkt;
    AVFrame *wrap;                /* points at the slot being encoded */
    long pts;                     /* frames encoded */
    long pushed;                  /* frames queued */
    /* the queue: nslot yuv420p frames of our own (size frame_bytes); it may
    ** grow up to cap slots while the encoder is still starting */
    size_t frame_bytes;
    int nslot, cap;
    uint8_t **slot;
    AVBufferRef **slotbuf;        /* the encoder's: each slot as an FFmpeg buffer (made
                                  ** on its first use; its memory stays the slot's) */
    int head, count;
    int opened;                   /* the encoder has started */
    int closing, failed;
    int fail_status;              /* KX_IO or KX_INTERNAL, once failed */
    char fail_msg[KX_PATH_MAX + 1024];
    pthread_mutex_t mu;
    pthread_cond_t not_empty, not_full;
    pthread_t thread;
    int thread_started;
    int file_open;                /* the temporary exists */
    int avio_open;                /* FFmpeg has it open */
};

static void averr(char *buf, size_t n, int e)
{
    if (av.av_strerror(e, buf, n) < 0) snprintf(buf, n, "error %d", e);
}

/* The free callback of a slot's FFmpeg buffer: the memory is the slot's,
** freed with the queue. */
static void keep_slot(void *opaque, uint8_t *data)
{
    (void)opaque;
    (void)data;
}

/* Sends a frame (NULL: flush) and writes the packets that come out.
** Returns 0, or -1 with the reason in v->fail_msg. */
static int encode(kx_video *v, AVFrame *f)
{
    char e[128];
    int rc = av.avcodec_send_frame(v->cc, f);
    if (rc < 0) {
        averr(e, sizeof e, rc);
        snprintf(v->fail_msg, sizeof v->fail_msg, "%s: encoding failed: %s", v->path, e);
        return -1;
    }
    for (;;) {
        rc = av.avcodec_receive_packet(v->cc, v->pkt);
        if (rc == AVERROR(EAGAIN) || rc == AVERROR_EOF) return 0;
        if (rc < 0) {
            averr(e, sizeof e, rc);
            snprintf(v->fail_msg, sizeof v->fail_msg, "%s: encoding failed: %s", v->path, e);
            return -1;
        }
        v->pkt->duration = 1;
        v->pkt->stream_index = v->st->index;
        av.av_packet_rescale_ts(v->pkt, v->cc->time_base, v->st->time_base);
        rc = av.av_interleaved_write_frame(v->oc, v->pkt);
        av.av_packet_unref(v->pkt);
        if (rc < 0) {
            averr(e, sizeof e, rc);
            snprintf(v->fail_msg, sizeof v->fail_msg, "%s: writing failed: %s", v->path, e);
            v->fail_status = KX_IO;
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

/* Into a slot: the Y plane (w x h), then U and V (w/2 x h/2 each). */
static void rgba_to_yuv420p(const unsigned char *rgba, int w, int h, uint8_t *yuv)
{
    uint8_t *Y = yuv, *U = Y + (size_t)w * h, *V = U + (size_t)(w / 2) * (h / 2);
    for (int y = 0; y < h; y += 2) {
        const unsigned char *r0 = rgba + (size_t)y * w * 4, *r1 = r0 + (size_t)w * 4;
        y_row(r0, Y + (size_t)y * w, w);
        y_row(r1, Y + (size_t)(y + 1) * w, w);
        uv_row(r0, r1, U + (size_t)(y / 2) * (w / 2), V + (size_t)(y / 2) * (w / 2), w / 2);
    }
}

/*
** The encoder's start, on its own thread so that a caller's frames are
** drawn meanwhile: FFmpeg's libraries (loaded here the first time: ~70 ms
** of dynamic linking), the MP4 muxer, libx264, the header.  Returns 0, or
** -1 with the reason and status in v->fail_msg and v->fail_status.
*/
static int start_encoder(kx_video *v)
{
    char e[128];
    char *m = v->fail_msg;
    size_t mz = sizeof v->fail_msg;
    v->fail_status = KX_INTERNAL;
    if (av_ready(v->path, m, mz) != 0) return -1;
    av.av_log_set_level(AV_LOG_WARNING);
    /* Always MP4, whatever the file is called. */
    int rc = av.avformat_alloc_output_context2(&v->oc, NULL, "mp4", v->path);
    if (rc < 0 || !v->oc) {
        snprintf(m, mz, "%s: no MP4 muxer in this FFmpeg", v->path);
        return -1;
    }
    const AVCodec *codec = av.avcodec_find_encoder_by_name("libx264");
    if (!codec) {
        snprintf(m, mz, "%s: this FFmpeg has no libx264 encoder", v->path);
        return -1;
    }
    v->cc = av.avcodec_alloc_context3(codec);
    v->pkt = av.av_packet_alloc();
    v->wrap = av.av_frame_alloc();
    if (!v->cc || !v->pkt || !v->wrap) {
        snprintf(m, mz, "%s: out of memory", v->path);
        return -1;
    }
    /* the frame that points at a slot: its format once, its planes a frame */
    v->wrap->format = AV_PIX_FMT_YUV420P;
    v->wrap->width = v->w;
    v->wrap->height = v->h;
    v->wrap->linesize[0] = v->w;
    v->wrap->linesize[1] = v->wrap->linesize[2] = v->w / 2;
    AVCodecContext *c = v->cc;
    c->width = v->w;
    c->height = v->h;
    c->pix_fmt = AV_PIX_FMT_YUV420P;
    c->time_base = (AVRational){ 1, v->fps };
    c->framerate = (AVRational){ v->fps, 1 };
    c->gop_size = 2 * v->fps;
    c->color_range = AVCOL_RANGE_MPEG;
    c->colorspace = AVCOL_SPC_SMPTE170M;    /* rgba_to_yuv420p's matrix, BT.601 */
    if (v->oc->oformat->flags & AVFMT_GLOBALHEADER) c->flags |= AV_CODEC_FLAG_GLOBAL_HEADER;
    /* x264's threads: half the processors, at least one.  Its own default
    ** (1.5 a processor, and lookahead threads) competes with the renderer
    ** beside it, the caller's thread and Mesa's rasterizer threads: on 2
    ** processors one x264 thread exports 640x480 at 12.4x real time
    ** against 9.8x and 1280x720 at 6.5x against 5.0x (bench_render 20,
    ** medians of 3), the same bytes. */
    long ncpu = sysconf(_SC_NPROCESSORS_ONLN);
    c->thread_count = ncpu >= 4 ? (int)(ncpu / 2) : 1;
    char crfs[16];
    snprintf(crfs, sizeof crfs, "%d", v->crf);
    if (av.av_opt_set(c->priv_data, "preset", v->preset, 0) < 0 ||
        av.av_opt_set(c->priv_data, "crf", crfs, 0) < 0) {
        snprintf(m, mz, "%s: libx264 refused preset '%s' or crf %d", v->path, v->preset, v->crf);
        return -1;
    }
    if ((rc = av.avcodec_open2(c, codec, NULL)) < 0) {
        averr(e, sizeof e, rc);
        snprintf(m, mz, "%s: cannot start libx264: %s", v->path, e);
        return -1;
    }
    v->st = av.avformat_new_stream(v->oc, NULL);
    if (!v->st || av.avcodec_parameters_from_context(v->st->codecpar, c) < 0) {
        snprintf(m, mz, "%s: out of memory", v->path);
        return -1;
    }
    v->st->time_base = c->time_base;
    v->st->avg_frame_rate = c->framerate;
    v->fail_status = KX_IO;
    if ((rc = av.avio_open(&v->oc->pb, v->out_proc, AVIO_FLAG_WRITE)) < 0) {
        averr(e, sizeof e, rc);
        snprintf(m, mz, "%s: cannot create: %s", v->path, e);
        return -1;
    }
    v->avio_open = 1;
    if ((rc = av.avformat_write_header(v->oc, NULL)) < 0) {
        averr(e, sizeof e, rc);
        snprintf(m, mz, "%s: writing the header failed: %s", v->path, e);
        return -1;
    }
    v->fail_status = 0;
    return 0;
}

static void *encoder_main(void *arg)
{
    kx_video *v = arg;
    int ok = start_encoder(v) == 0;
    pthread_mutex_lock(&v->mu);
    if (ok) v->opened = 1;
    else v->failed = 1;
    pthread_cond_broadcast(&v->not_full);    /* a producer waiting learns it */
    pthread_mutex_unlock(&v->mu);
    for (;;) {
        pthread_mutex_lock(&v->mu);
        while (v->count == 0 && !v->closing) pthread_cond_wait(&v->not_empty, &v->mu);
        if (v->count == 0) {                 /* closing and drained */
            pthread_mutex_unlock(&v->mu);
            break;
        }
        int failed = v->failed;
        uint8_t *yuv = v->slot[v->head];
        pthread_mutex_unlock(&v->mu);
        int rc = -1;
        if (!failed) {
            /* Reference-counted, so avcodec_send_frame takes a reference
            ** instead of a copy of its own; libx264 copies the picture into
            ** its own frame before avcodec_send_frame/receive_packet return
            ** (checked below: the slot is written again only when FFmpeg
            ** holds no reference to it). */
            AVFrame *f = v->wrap;
            AVBufferRef **sb = &v->slotbuf[v->head];
            if (!*sb) *sb = av.av_buffer_create(yuv, v->frame_bytes, keep_slot, NULL, 0);
            if (*sb && (f->buf[0] = av.av_buffer_ref(*sb))) {
                f->data[0] = yuv;
                f->data[1] = yuv + (size_t)v->w * v->h;
                f->data[2] = f->data[1] + (size_t)(v->w / 2) * (v->h / 2);
                f->pts = v->pts++;
                rc = encode(v, f);
                av.av_buffer_unref(&f->buf[0]);
                if (rc == 0 && av.av_buffer_get_ref_count(*sb) != 1) {
                    snprintf(v->fail_msg, sizeof v->fail_msg, "%s: internal: FFmpeg kept a "
                             "reference to a frame it had encoded", v->path);
                    rc = -1;
                }
            } else {
                snprintf(v->fail_msg, sizeof v->fail_msg, "%s: out of memory", v->path);
            }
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

/* After the encoder thread has ended (or never started). */
static void release(kx_video *v)
{
    if (v->cc) av.avcodec_free_context(&v->cc);
    if (v->oc) {
        if (v->avio_open) av.avio_closep(&v->oc->pb);
        av.avformat_free_context(v->oc);
    }
    if (v->file_open) kx_file_replace_abort(&v->out);
    if (v->pkt) av.av_packet_free(&v->pkt);
    if (v->wrap) av.av_frame_free(&v->wrap);
    if (v->slotbuf)
        for (int i = 0; i < v->cap; i++)
            if (v->slotbuf[i]) av.av_buffer_unref(&v->slotbuf[i]);
    free(v->slotbuf);
    if (v->slot)
        for (int i = 0; i < v->nslot; i++) free(v->slot[i]);
    free(v->slot);
    pthread_mutex_destroy(&v->mu);
    pthread_cond_destroy(&v->not_empty);
    pthread_cond_destroy(&v->not_full);
    free(v);
}

/* The most frames held while the encoder starts: 32 MB of them. */
#define KX_VIDEO_START_BYTES (32u << 20)

int kx_video_open(const char *path, int w, int h, int fps, const kx_video_opts *opts,
                  kx_video **out, char *err, size_t errsz)
{
    *out = NULL;
    /* The file is written beside the target and renamed over it: only onto
    ** a regular file (never replace a device such as /dev/full). */
    struct stat st;
    if (stat(path, &st) == 0 && !S_ISREG(st.st_mode)) {
        snprintf(err, errsz, "%s: exists and is not a regular file", path);
        return KX_IO;
    }
    const kx_bound *fb = kx_bound_get(KX_BOUND_FPS), *sz = kx_bound_get(KX_BOUND_SIZE_PX);
    if (w < sz->lo || h < sz->lo || w > sz->hi || h > sz->hi || (w | h) & 1 || fps < fb->lo ||
        fps > fb->hi) {
        snprintf(err, errsz, "%s: bad video format %dx%d at %d fps", path, w, h, fps);
        return KX_INTERNAL;
    }
    kx_video *v = calloc(1, sizeof *v);
    if (!v) { snprintf(err, errsz, "%s: out of memory", path); return KX_INTERNAL; }
    pthread_mutex_init(&v->mu, NULL);
    pthread_cond_init(&v->not_empty, NULL);
    pthread_cond_init(&v->not_full, NULL);
    v->w = w;
    v->h = h;
    v->fps = fps;
    if (kx_path_fmt(v->path, sizeof v->path, err, errsz, "%s", path) != 0) {
        release(v);
        return KX_INTERNAL;
    }
    const char *preset = opts && opts->preset ? opts->preset : "veryfast";
    if (strlen(preset) >= sizeof v->preset) {
        snprintf(err, errsz, "%s: libx264 has no preset '%.40s'", path, preset);
        release(v);
        return KX_INTERNAL;
    }
    snprintf(v->preset, sizeof v->preset, "%s", preset);
    v->crf = opts && opts->crf > 0 ? opts->crf : 23;
    v->nslot = opts && opts->queue > 0 ? opts->queue : 4;
    v->frame_bytes = (size_t)w * h + 2 * (size_t)(w / 2) * (h / 2);
    size_t cap = KX_VIDEO_START_BYTES / v->frame_bytes;
    int capn = cap < 1024 ? (int)cap : 1024;
    v->cap = capn > v->nslot ? capn : v->nslot;       /* never fewer than the queue */
    v->slot = calloc((size_t)v->cap, sizeof *v->slot);
    v->slotbuf = calloc((size_t)v->cap, sizeof *v->slotbuf);
    if (!v->slot || !v->slotbuf) {
        snprintf(err, errsz, "%s: out of memory", path);
        release(v);
        return KX_INTERNAL;
    }
    for (int i = 0; i < v->nslot; i++)
        if (!(v->slot[i] = malloc(v->frame_bytes))) {
            v->nslot = i;
            snprintf(err, errsz, "%s: out of memory", path);
            release(v);
            return KX_INTERNAL;
        }
    /* The temporary is created by mkstemp (kx_file.h) and handed to FFmpeg
    ** as /proc/self/fd/N, which names the file already open, never a path
    ** someone could have replaced by a symlink. */
    if (kx_file_replace_begin(&v->out, path, err, errsz) != 0) {
        release(v);
        return KX_IO;
    }
    v->file_open = 1;
    snprintf(v->out_proc, sizeof v->out_proc, "/proc/self/fd/%d", v->out.fd);
    if (pthread_create(&v->thread, NULL, encoder_main, v) != 0) {
        snprintf(err, errsz, "%s: cannot start the encoding thread", path);
        release(v);
        return KX_INTERNAL;
    }
    v->thread_started = 1;
    *out = v;
    return KX_OK;
}

int kx_video_push(kx_video *v, const unsigned char *rgba, char *err, size_t errsz)
{
    pthread_mutex_lock(&v->mu);
    if (v->count == v->nslot && !v->opened && !v->failed && v->head == 0 &&
        v->nslot < v->cap) {
        /* the encoder is still starting: hold the frame in a new slot (the
        ** queue is still linear, head 0, so it grows at its end) */
        uint8_t *b = malloc(v->frame_bytes);
        if (b) v->slot[v->nslot++] = b;
    }
    while (v->count == v->nslot && !v->failed) pthread_cond_wait(&v->not_full, &v->mu);
    if (v->failed) {
        int st = v->fail_status ? v->fail_status : KX_INTERNAL;
        snprintf(err, errsz, "%s", v->fail_msg);
        pthread_mutex_unlock(&v->mu);
        return st;
    }
    int tail = (v->head + v->count) % v->nslot;
    uint8_t *yuv = v->slot[tail];
    pthread_mutex_unlock(&v->mu);
    /* the slot at tail is the producer's until it is counted in */
    rgba_to_yuv420p(rgba, v->w, v->h, yuv);
    pthread_mutex_lock(&v->mu);
    v->count++;
    v->pushed++;
    pthread_cond_signal(&v->not_empty);
    pthread_mutex_unlock(&v->mu);
    return KX_OK;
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

int kx_video_close(kx_video *v, char *err, size_t errsz)
{
    char e[128];
    stop_thread(v);
    int rc = v->failed ? -1 : encode(v, NULL);
    if (rc != 0) {
        int st = v->fail_status ? v->fail_status : KX_INTERNAL;
        snprintf(err, errsz, "%s", v->fail_msg);
        release(v);
        return st;
    }
    if ((rc = av.av_write_trailer(v->oc)) < 0) {
        averr(e, sizeof e, rc);
        snprintf(err, errsz, "%s: finishing the file failed: %s", v->path, e);
        release(v);
        return KX_IO;
    }
    rc = av.avio_closep(&v->oc->pb);
    v->avio_open = 0;
    if (rc < 0) {
        averr(e, sizeof e, rc);
        snprintf(err, errsz, "%s: closing the file failed: %s", v->path, e);
        release(v);
        return KX_IO;
    }
    if (kx_file_replace_commit(&v->out, 0, err, errsz) != 0) {
        v->file_open = 0;          /* commit removes the temporary on failure */
        release(v);
        return KX_IO;
    }
    v->file_open = 0;
    release(v);
    return KX_OK;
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

int kx_video_probe(const char *path, kx_video_info *out, char *err, size_t errsz)
{
    char e[128];
    memset(out, 0, sizeof *out);
    if (av_ready(path, err, errsz) != 0) return -1;
    AVFormatContext *ic = NULL;
    int rc = av.avformat_open_input(&ic, path, NULL, NULL);
    if (rc < 0) {
        averr(e, sizeof e, rc);
        snprintf(err, errsz, "%s: cannot open: %s", path, e);
        return -1;
    }
    if ((rc = av.avformat_find_stream_info(ic, NULL)) < 0) {
        averr(e, sizeof e, rc);
        snprintf(err, errsz, "%s: cannot read: %s", path, e);
        av.avformat_close_input(&ic);
        return -1;
    }
    int vs = -1;
    for (unsigned i = 0; i < ic->nb_streams && vs < 0; i++)
        if (ic->streams[i]->codecpar->codec_type == AVMEDIA_TYPE_VIDEO) vs = (int)i;
    if (vs < 0) {
        snprintf(err, errsz, "%s: no video stream", path);
        av.avformat_close_input(&ic);
        return -1;
    }
    const AVStream *st = ic->streams[vs];
    const AVCodecParameters *cp = st->codecpar;
    snprintf(out->codec, sizeof out->codec, "%s", av.avcodec_get_name(cp->codec_id));
    const char *pf = av.av_get_pix_fmt_name((enum AVPixelFormat)cp->format);
    snprintf(out->pix_fmt, sizeof out->pix_fmt, "%s", pf ? pf : "unknown");
    out->width = cp->width;
    out->height = cp->height;
    out->fps = st->avg_frame_rate.den ? (double)st->avg_frame_rate.num / st->avg_frame_rate.den : 0;
    out->duration = ic->duration > 0 ? ic->duration / (double)AV_TIME_BASE : 0;
    AVPacket *pkt = av.av_packet_alloc();
    if (!pkt) {
        av.avformat_close_input(&ic);
        snprintf(err, errsz, "%s: out of memory", path);
        return -1;
    }
    while (av.av_read_frame(ic, pkt) >= 0) {
        if (pkt->stream_index == vs) out->frames++;
        av.av_packet_unref(pkt);
    }
    av.av_packet_free(&pkt);
    av.avformat_close_input(&ic);
    return 0;
}
