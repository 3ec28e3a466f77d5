/*
** kx_live_window — the live session's window (plain Xlib, no GL context:
** the frames are drawn by OSMesa through kx_render and shown with
** XPutImage).  kx_live_window itself is declared in kx_live.h; this header
** holds the settings cmd_live.c can pass before calling it.
*/
#ifndef KX_LIVE_WINDOW_H_
#define KX_LIVE_WINDOW_H_

#include <stddef.h>

#define KX_LIVE_WIN_W 1280             /* default size, pixels */
#define KX_LIVE_WIN_H 720

/*
** Parses a window size "WxH" (both even, 320..4096 by 240..4096) for the
** next kx_live_window call (`--size`).  Returns 0, or -1 with the reason.
*/
int kx_live_window_size(const char *arg, char *err, size_t errsz);

/*
** Checks that an X display can be opened (and closes it again), so a caller
** can refuse before it creates a run directory.  Returns 0, or -1 with
** "cannot open the X display ...; use --headless" in err.
*/
int kx_live_window_probe(char *err, size_t errsz);

#endif
