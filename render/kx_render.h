/*
** kx_render — off-screen rendering of the exoskeleton (OSMesa, Mesa's
** llvmpipe, fixed-function GL): the meshes of all 8 elements placed by a
** solved pose, per-element colours and two lights fixed to the camera, a
** floor grid, an optional translucent patient leg (thigh, shank and foot
** sized from the patient's height: Winter's thigh 0.245 h, shank 0.246 h,
** foot 0.152 h) and the HUD (kx_hud).
**
** World = the thigh frame (x anterior, y superior, z lateral, metres); the
** thigh (element 0) is fixed.  Pixels come back RGBA, top row first.
** One renderer per thread: its GL context is current on the thread that
** created it.
*/
#ifndef KX_RENDER_H
#define KX_RENDER_H

#include <stddef.h>
#include "kx_base.h"
#include "kx_hud.h"
#include "kx_kin.h"
#include "kx_model.h"

/* enum kx_camera, kx_camera_name and kx_camera_parse: kx_base.h */

typedef struct kx_render kx_render;

/*
** A renderer for frames of w x h pixels (both even, in KX_BOUND_SIZE_PX) of the model
** (which must outlive it).  Loads the HUD font.  Returns 0, or -1 with the
** reason in err (no OSMesa context, a missing font, out of memory).
*/
int kx_render_create(int w, int h, const kx_model *m, kx_render **out,
                     char *err, size_t errsz);
void kx_render_destroy(kx_render *r);

/* The translucent patient leg: on by default. */
void kx_render_set_leg(kx_render *r, int on);

/* The thigh's hip flexion (rad) for later frames: the mechanism and the leg
** turn about the thigh frame's origin (the hip pivot), the floor and the
** camera stay (issue 12; 0, the default, is the paper's vertical thigh). */
void kx_render_set_hip(kx_render *r, double psi);

/* Multisampling for later frames (0: off, the default; 4: smoother edges at
** several times the cost, for stills).  Returns the count in effect. */
int kx_render_set_antialias(kx_render *r, int samples);

/*
** Draws one frame: every element at its frame for the pose (q is what
** matters; rates unused), from the camera, with the HUD if hud is non-NULL.
** Returns 0, or -1 with the reason (a GL error).
*/
int kx_render_draw(kx_render *r, const kx_pose *pose, int camera,
                   const kx_hud_info *hud, char *err, size_t errsz);

/* The last frame: w x h RGBA, top row first, alpha 255.  Valid until the
** next draw or destroy. */
const unsigned char *kx_render_pixels(const kx_render *r);

/* The camera's view-projection matrix (column-major, OpenGL's convention:
** clip = vp * [x y z 1]^T, world coordinates in metres). */
void kx_render_view_proj(const kx_render *r, int camera, double vp[16]);

/* Pixel position (x right, y down, pixel centres at +0.5) of a world point
** seen from the camera; returns its depth in clip w (negative: behind). */
double kx_render_project(const kx_render *r, int camera, const double p[3],
                         double px[2]);

/* Element colour (0..7) as sRGB bytes; the leg's colour for body -1. */
void kx_render_body_rgb(int body, unsigned char rgb[3]);

/* Triangles drawn per frame (elements, plus the leg when on). */
long kx_render_triangles(const kx_render *r);

/* The floor's height (y, m) in the thigh frame. */
double kx_render_floor_y(const kx_render *r);
/* The drawn tibia's distal end, m along element 7's x from H: the mesh's
** end scaled with the patient's shank (h / 1.70; 433 mm at 1.70 m). */
double kx_render_tibia_end(const kx_render *r);

#endif
