#define _GNU_SOURCE                /* dlopen flags */
#include "kx_render_load.h"

#include <dlfcn.h>
#include <limits.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

#ifndef KX_RENDER_MODULE_REL
#define KX_RENDER_MODULE_REL "../lib/kneexo"   /* from bin/ of an installation */
#endif

static const kx_render_api *loaded;

/* Checks a loaded module's table; 0, or -1 with the reason. */
static int check(const char *path, const kx_render_api *a, char *err, size_t errsz)
{
    if (!a || a->version != KX_RENDER_API_VERSION || a->size_api != sizeof *a ||
        a->size_replay_opts != sizeof(kx_replay_opts) || a->size_live != sizeof(kx_live) ||
        a->size_live_window_opts != sizeof(kx_live_window_opts) ||
        !a->kx_version || strcmp(a->kx_version, KX_VERSION) != 0) {
        snprintf(err, errsz, "%s: the render module is of another build (kneexo %s, "
                 "interface %d; this is kneexo %s, interface %d): reinstall kneexo",
                 path, a && a->kx_version ? a->kx_version : "?", a ? a->version : 0,
                 KX_VERSION, KX_RENDER_API_VERSION);
        return -1;
    }
    return 0;
}

const kx_render_api *kx_render_load(char *err, size_t errsz)
{
    if (loaded) return loaded;
    char self[PATH_MAX];
    ssize_t n = readlink("/proc/self/exe", self, sizeof self - 1);
    if (n <= 0) {
        snprintf(err, errsz, "cannot find the render module %s: /proc/self/exe "
                 "unreadable", KX_RENDER_MODULE_FILE);
        return NULL;
    }
    self[n] = 0;
    char *slash = strrchr(self, '/');
    if (slash) *slash = 0;
    char cand[2][PATH_MAX + 64];
    snprintf(cand[0], sizeof cand[0], "%.*s/%s", PATH_MAX, self, KX_RENDER_MODULE_FILE);
    snprintf(cand[1], sizeof cand[1], "%.*s/%s/%s", PATH_MAX, self, KX_RENDER_MODULE_REL,
             KX_RENDER_MODULE_FILE);
    for (int i = 0; i < 2; i++) {
        if (access(cand[i], F_OK) != 0) continue;
        /* RTLD_LOCAL: the module's symbols (its own copies of the lower
        ** layers) stay its own; it is never closed (Mesa, threads). */
        void *h = dlopen(cand[i], RTLD_NOW | RTLD_LOCAL);
        if (!h) {
            const char *e = dlerror();
            snprintf(err, errsz, "cannot load the render module: %s", e ? e : cand[i]);
            return NULL;
        }
        const kx_render_api *(*entry)(void);
        void *sym = dlsym(h, KX_RENDER_MODULE_ENTRY);
        if (!sym) {
            snprintf(err, errsz, "%s: no %s (the render module is of another build): "
                     "reinstall kneexo", cand[i], KX_RENDER_MODULE_ENTRY);
            return NULL;
        }
        memcpy(&entry, &sym, sizeof entry);
        const kx_render_api *a = entry();
        if (check(cand[i], a, err, errsz) != 0) return NULL;
        loaded = a;
        return a;
    }
    snprintf(err, errsz, "the render module %s is missing (looked for %s and %s); "
             "drawing needs it: reinstall kneexo (cmake --install puts it in "
             "<prefix>/lib/kneexo/)", KX_RENDER_MODULE_FILE, cand[0], cand[1]);
    return NULL;
}
