/*
** kx_render_module — the render layer as a separately loaded module
** (kneexo-render.so, a CMake MODULE built from this file and kxrender):
** everything that links OSMesa (Mesa, LLVM), FreeType and X11 lives behind
** it, so the commands that do not draw never load those libraries.  app/
** opens it (dlopen, app/kx_render_load) only for the commands that draw:
** render, snapshot, the live window, run --video / output: video: true.
**
** One exported entry point, KX_RENDER_MODULE_ENTRY, returns the table
** below.  Its name carries the interface's version, and the table repeats
** it together with the sizes of the structures both sides share, so a
** module of another build is refused rather than misread.
*/
#ifndef KX_RENDER_MODULE_H
#define KX_RENDER_MODULE_H

#include <stddef.h>
#include "kx_live_window.h"
#include "kx_replay.h"

#define KX_RENDER_API_VERSION 1
#define KX_RENDER_MODULE_FILE "kneexo-render.so"
#define KX_RENDER_MODULE_ENTRY "kx_render_module_v1"

typedef struct kx_render_api {
    int version;                 /* KX_RENDER_API_VERSION */
    const char *kx_version;      /* KX_VERSION of the build */
    size_t size_api, size_replay_opts, size_live, size_live_window_opts;
    /* kx_replay.h */
    int (*replay_video)(const char *dir, const kx_replay_opts *o, char *out_path,
                        size_t out_sz, char *err, size_t errsz);
    int (*replay_snapshot)(const char *dir, double t, const kx_replay_opts *o,
                           char *out_path, size_t out_sz, char *err, size_t errsz);
    /* kx_live_window.h */
    int (*live_window_probe)(kx_live_window_opts *o, char *err, size_t errsz);
    int (*live_window)(kx_live *L, const kx_live_window_opts *o, char *msg, size_t msgsz);
} kx_render_api;

/* The entry point (the only symbol the module exports). */
const kx_render_api *kx_render_module_v1(void);

#endif
