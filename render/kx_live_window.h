/*
** kx_live_window — the live session's window (plain Xlib, no GL context:
** the frames are drawn by OSMesa through kx_render and shown with
** XPutImage), showing a live session (sessions/kx_live.h) as it runs.
** Part of the render module (kx_render_module.h): only it links X11.
*/
#ifndef KX_LIVE_WINDOW_H_
#define KX_LIVE_WINDOW_H_

#include <stddef.h>
#include "kx_live.h"

#define KX_LIVE_WIN_W 1280             /* default size, pixels */
#define KX_LIVE_WIN_H 720

typedef struct kx_live_window_opts {
    double speed;                      /* real-time factor */
    int w, h;                          /* pixels; 0: $KX_LIVE_SIZE or the default */
    int quiet;                         /* no frame statistics on stdout */
} kx_live_window_opts;

/* The window's size "WxH" (`--size`, $KX_LIVE_SIZE): kx_arg_window_size
** (io/kx_args.h), so app/ checks the flag without loading the module. */

/*
** Checks the window's test settings from the environment (o->w, o->h set
** from $KX_LIVE_SIZE when still 0) and that an X display can be opened (and
** closes it again), so a caller can refuse before it creates a run
** directory.  Returns 0, or -1 with "cannot open the X display ...; use
** --headless" in err.
*/
int kx_live_window_probe(kx_live_window_opts *o, char *err, size_t errsz);

/* The window: renders the run in real time (o->speed x), keys change it.
** Returns a kx_status (KX_BAD_INPUT when no display can be opened). */
int kx_live_window(kx_live *L, const kx_live_window_opts *o, char *msg, size_t msgsz);

#endif
