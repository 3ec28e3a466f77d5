#include "kx_fuzz_util.h"
#include "kx_mesh_load.h"
#include "kx_model_file.h"

#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

static char tmpdir[512];
static char lastpath[768];

static void remove_tmpdir(void)
{
    if (!tmpdir[0]) return;
    char cmd[600];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", tmpdir);
    if (system(cmd) != 0) { /* nothing more to do at exit */ }
}

void kx_fuzz_fail(const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    fputs("kx_fuzz: ", stderr);
    vfprintf(stderr, fmt, ap);
    fputc('\n', stderr);
    va_end(ap);
    abort();
}

const char *kx_fuzz_file(const char *name, const uint8_t *data, size_t size)
{
    if (!tmpdir[0]) {
        const char *base = getenv("TMPDIR");
        struct stat st;
        if (!base || !*base) base = stat("/dev/shm", &st) == 0 ? "/dev/shm" : "/tmp";
        snprintf(tmpdir, sizeof tmpdir, "%s/kxfuzz.XXXXXX", base);
        if (!mkdtemp(tmpdir)) kx_fuzz_fail("cannot make a directory under %s", base);
        atexit(remove_tmpdir);
    }
    snprintf(lastpath, sizeof lastpath, "%s/%s", tmpdir, name);
    FILE *f = fopen(lastpath, "wb");
    if (!f) kx_fuzz_fail("cannot write %s", lastpath);
    if (size && fwrite(data, 1, size, f) != size) kx_fuzz_fail("cannot write %s", lastpath);
    if (fclose(f) != 0) kx_fuzz_fail("cannot write %s", lastpath);
    return lastpath;
}

static kx_model_spec spec;
static kx_mesh meshes[KX_NBODY];
static int loaded;

static void load_assets(void)
{
    if (loaded) return;
    char err[1024], path[1024];
    snprintf(path, sizeof path, "%s/kneexo-model.yaml", KX_ASSET_DIR);
    if (kx_model_file_load(path, &spec, err, sizeof err) != 0)
        kx_fuzz_fail("cannot load the model file: %s", err);
    for (int i = 0; i < KX_NBODY; i++) {
        snprintf(path, sizeof path, "%s/meshes/%s", KX_ASSET_DIR, spec.element[i].mesh);
        if (kx_mesh_load(path, 1e-3, &meshes[i], err, sizeof err) != 0)
            kx_fuzz_fail("cannot load a mesh: %s", err);
    }
    loaded = 1;
}

const kx_model_spec *kx_fuzz_spec(void) { load_assets(); return &spec; }
const kx_mesh *kx_fuzz_meshes(void) { load_assets(); return meshes; }

void kx_fuzz_expect_message(const char *err, size_t errsz, const char *what)
{
    if (memchr(err, '\0', errsz) == NULL) kx_fuzz_fail("%s: message not terminated", what);
    if (err[0] == '\0') kx_fuzz_fail("%s refused the input without a message", what);
}
