/*
** kx_video — H.264 video files (libx264 through libavcodec/libavformat,
** yuv420p, constant frame rate; MP4 unless the file name says otherwise).
** Encoding runs on its own thread behind a small bounded queue of frames, so
** it overlaps the rendering: kx_video_push copies a frame in and returns as
** soon as a slot is free.
**
** The file is written under a temporary name beside the target and renamed
** into place by kx_video_close, so a failed or aborted export leaves no
** partial video.  Every call that can fail returns an enum kx_status
** (kx_base.h): KX_OK; KX_IO when the cause is I/O (the directory, the disk,
** an existing target that is not a regular file); KX_INTERNAL otherwise
** (FFmpeg missing or refusing, memory, a bad format), with the reason in err.
**
** FFmpeg's libraries are loaded (dlopen) at the first open or probe rather
** than linked, so programs that never write a video do not load them (they
** carry start-up code valgrind cannot run).
*/
#ifndef KX_VIDEO_H
#define KX_VIDEO_H

#include <stddef.h>

typedef struct kx_video_opts {
    const char *preset;     /* x264 preset; NULL: "veryfast" */
    int crf;                /* quality; <= 0: 23 */
    int queue;              /* frames in flight; <= 0: 4 */
} kx_video_opts;

typedef struct kx_video kx_video;


/* Opens path for w x h RGBA frames (even sizes) at fps frames a second.
** opts may be NULL.  Returns a kx_status (KX_OK: *out is the video).  What
** can be checked at once is: the format, the target (KX_IO: not a regular
** file, a folder that refuses the temporary).  The encoder itself starts
** on the encoding thread (FFmpeg loaded the first time, libx264 opened, the
** header written) while the caller goes on; frames pushed meanwhile are
** held (up to 32 MB of them), and a failure to start is returned by the
** next push or by close. */
int kx_video_open(const char *path, int w, int h, int fps, const kx_video_opts *opts,
                  kx_video **out, char *err, size_t errsz);

/* Queues one frame (w x h RGBA, top row first; copied).  Blocks while the
** queue is full.  Returns KX_OK, or the encoder's failure (its status and
** reason). */
int kx_video_push(kx_video *v, const unsigned char *rgba, char *err, size_t errsz);

/* Encodes what is queued, finishes the file and renames it into place;
** frees v in every case.  Returns a kx_status (a failure leaves no file
** behind). */
int kx_video_close(kx_video *v, char *err, size_t errsz);

/* Stops, deletes the temporary file and frees v. */
void kx_video_abort(kx_video *v);

/* Frames pushed so far. */
long kx_video_frames(const kx_video *v);

/* What a video file holds (its first video stream). */
typedef struct kx_video_info {
    char codec[32];          /* "h264" */
    char pix_fmt[32];        /* "yuv420p" */
    int width, height;
    double fps;              /* average frame rate */
    long frames;             /* packets of the stream (one a frame for H.264) */
    double duration;         /* s, the container's */
} kx_video_info;

/* Reads a video back (for tests and checks).  Returns 0, or -1 with the
** reason in err. */
int kx_video_probe(const char *path, kx_video_info *out, char *err, size_t errsz);

#endif
