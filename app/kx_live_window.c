/*
** kx_live_window — the live session in an X11 window (stub while it is
** being written: reports that no window is available).
*/
#include "kx_cmd.h"
#include "kx_live.h"

#include <stdio.h>

int kx_live_window(kx_live *L, double speed, char *msg, size_t msgsz)
{
    (void)L;
    (void)speed;
    snprintf(msg, msgsz, "cannot open the X display (window not built yet); use --headless");
    return KX_EXIT_USAGE;
}
