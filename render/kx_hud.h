/*
** kx_hud — the heads-up display drawn into a rendered frame: session and
** phase, time, knee commanded and achieved, actuator force as a number and
** a bar against the run's force limit, and the safety status.  Text through
** FreeType with DejaVu Sans; drawn on the CPU into an RGBA buffer (top row
** first), so it knows nothing of GL.
*/
#ifndef KX_HUD_H
#define KX_HUD_H

#include <stddef.h>

/* Colour of the HUD's body text (what a test looks for in the panel). */
#define KX_HUD_TEXT_R 240
#define KX_HUD_TEXT_G 240
#define KX_HUD_TEXT_B 240

enum kx_hud_state { KX_HUD_OK = 0, KX_HUD_STOPPING = 1, KX_HUD_HELD = 2 };

/* What one frame shows.  Strings may be NULL (shown as "-"). */
typedef struct kx_hud_info {
    const char *session;        /* session name */
    const char *phase;          /* current phase's name */
    int phase_index, nphases;   /* 0-based index, count (nphases 0: unknown) */
    double t, t_end;            /* s */
    double knee_cmd_deg, knee_deg;
    double force_N;             /* actuator force, signed */
    double force_max_N;         /* the run's |force| limit (<= 0: no bar) */
    int state;                  /* enum kx_hud_state */
    const char *cause;          /* safety stop's cause, when state != OK */
} kx_hud_info;

typedef struct kx_hud kx_hud;

/*
** Prepares a HUD for frames of w x h pixels: loads the font (font_path NULL:
** $KNEEXO_FONT or kx_font.h's KX_FONT_DEFAULT) at a size that follows the frame's
** height and caches its glyphs.  Returns 0, or -1 with the reason in err
** (a missing font names the file and the package that provides it).
*/
int kx_hud_create(int w, int h, const char *font_path, kx_hud **out,
                  char *err, size_t errsz);
void kx_hud_destroy(kx_hud *hud);

/* Draws the HUD into rgba (w x h given at create, 4 bytes a pixel). */
void kx_hud_draw(const kx_hud *hud, unsigned char *rgba, const kx_hud_info *info);

/* The panel's rectangle in pixels: [x0, x1) x [y0, y1), y down. */
void kx_hud_panel(const kx_hud *hud, int *x0, int *y0, int *x1, int *y1);

/* Width in pixels of UTF-8 text in the HUD's font. */
int kx_hud_text_width(const kx_hud *hud, const char *utf8);

#endif
