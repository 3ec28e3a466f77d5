#include "kx_render_module.h"

/* The only symbol of kneexo-render.so that is visible (render/module.map);
** everything else, including its copies of the lower layers, binds inside
** the module. */
const kx_render_api *kx_render_module_v1(void)
{
    static const kx_render_api api = {
        KX_RENDER_API_VERSION, KX_VERSION,
        sizeof(kx_render_api), sizeof(kx_replay_opts), sizeof(kx_live),
        sizeof(kx_live_window_opts),
        kx_replay_video, kx_replay_snapshot,
        kx_live_window_probe, kx_live_window,
    };
    return &api;
}
