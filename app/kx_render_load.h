/*
** kx_render_load — opens the render module (render/kx_render_module.h) the
** first time a command draws: kneexo-render.so beside the executable (a
** build tree), then KX_RENDER_MODULE_REL/kneexo-render.so from the
** executable's folder (an installation: <prefix>/lib/kneexo/).  The
** commands that do not draw never call it, so they never load Mesa, LLVM,
** FreeType or X11.
*/
#ifndef KX_RENDER_LOAD_H
#define KX_RENDER_LOAD_H

#include <stddef.h>
#include "kx_render_module.h"

/*
** The module's table (loaded once, kept loaded).  Returns NULL with the
** reason in err: not found (the paths looked in), not loadable (dlerror),
** or of another build (its version).
*/
const kx_render_api *kx_render_load(char *err, size_t errsz);

#endif
