/*
** test_mesh_cache — the mesh cache: a hit gives exactly what the import
** gives, truncated or corrupted entries are ignored and rewritten, a changed
** file, scale or name's format never hits a stale entry, workers starting
** together leave one whole entry, and failures are refused as before.
*/
#define _GNU_SOURCE
#include <dirent.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "kx_mesh.h"
#include "kx_file.h"
#include "kx_mesh_cache.h"
#include "kx_mesh_load.h"
#include "kx_test.h"
#include "kx_base.h"

static char tmpdir[256];

static int same_mesh(const kx_mesh *a, const kx_mesh *b)
{
    return a->nvert == b->nvert && a->ntri == b->ntri && a->nvert > 0 &&
           memcmp(a->vert, b->vert, (size_t)a->nvert * 3 * sizeof(double)) == 0 &&
           memcmp(a->tri, b->tri, (size_t)a->ntri * 3 * sizeof(int)) == 0;
}

static int write_file(const char *path, const void *p, size_t n)
{
    FILE *f = fopen(path, "wb");
    if (!f) return -1;
    fwrite(p, 1, n, f);
    return fclose(f);
}

static long file_size(const char *path)
{
    struct stat st;
    return stat(path, &st) == 0 ? (long)st.st_size : -1;
}

/* Entries and temporary files in the cache folder. */
static void count_dir(const char *dir, int *entries, int *temps)
{
    *entries = *temps = 0;
    DIR *d = opendir(dir);
    if (!d) return;
    struct dirent *e;
    while ((e = readdir(d)) != NULL) {
        if (strncmp(e->d_name, "mesh-", 5) == 0) (*entries)++;
        /* kx_file_write_atomic's temporaries: ".NAME.XXXXXX" */
        if (e->d_name[0] == '.' && strcmp(e->d_name, ".") != 0 &&
            strcmp(e->d_name, "..") != 0) (*temps)++;
    }
    closedir(d);
}

static int load_how(const char *path, double scale, kx_mesh *m)
{
    char err[512];
    int how = -1;
    if (kx_mesh_load_cached(path, scale, m, &how, err, sizeof err) != 0) {
        fprintf(stderr, "load %s: %s\n", path, err);
        return -1;
    }
    return how;
}

static void test_hit_miss_corrupt(void)
{
    char err[512], entry[4096], cdir[4096];
    const char *path = KX_ASSET_DIR "/meshes/rod.obj";
    kx_mesh ref, m;
    CHECK(kx_mesh_load(path, 1e-3, &ref, err, sizeof err) == 0);
    char *data;
    size_t len;
    CHECK(kx_file_read_all(path, KX_MESH_FILE_MAX, &data, &len, err, sizeof err) == 0);
    CHECK(kx_mesh_cache_dir(cdir, sizeof cdir) == 0);
    CHECK(strncmp(cdir, tmpdir, strlen(tmpdir)) == 0);
    CHECK(kx_mesh_cache_entry_path(path, data, len, 1e-3, entry, sizeof entry) == 0);
    CHECK(file_size(entry) == -1);

    CHECK(load_how(path, 1e-3, &m) == KX_MESH_CACHE_MISS);
    CHECK(same_mesh(&m, &ref));
    kx_mesh_free(&m);
    long full = file_size(entry);
    CHECK(full > 1000);
    CHECK(load_how(path, 1e-3, &m) == KX_MESH_CACHE_HIT);
    CHECK(same_mesh(&m, &ref));
    kx_mesh_free(&m);

    /* Truncated: every length from 0 to full-1 in steps is a miss. */
    FILE *f = fopen(entry, "rb");
    char *whole = malloc((size_t)full);
    CHECK(f && fread(whole, 1, (size_t)full, f) == (size_t)full);
    if (f) fclose(f);
    long cuts[] = { 0, 7, 80, full / 2, full - 8, full - 1 };
    for (size_t i = 0; i < sizeof cuts / sizeof cuts[0]; i++) {
        CHECK(write_file(entry, whole, (size_t)cuts[i]) == 0);
        CHECK(load_how(path, 1e-3, &m) == KX_MESH_CACHE_MISS);
        CHECK(same_mesh(&m, &ref));
        kx_mesh_free(&m);
        CHECK(file_size(entry) == full);   /* rewritten whole */
    }
    /* One flipped bit anywhere (magic, key, counts, a vertex, a triangle,
    ** the checksum) is a miss. */
    long at[] = { 0, 10, 73, 100, full / 2, full - 100, full - 1 };
    for (size_t i = 0; i < sizeof at / sizeof at[0]; i++) {
        char *bad = malloc((size_t)full);
        memcpy(bad, whole, (size_t)full);
        bad[at[i]] ^= 0x10;
        CHECK(write_file(entry, bad, (size_t)full) == 0);
        free(bad);
        CHECK(load_how(path, 1e-3, &m) == KX_MESH_CACHE_MISS);
        CHECK(same_mesh(&m, &ref));
        kx_mesh_free(&m);
    }
    /* A longer file (garbage appended) is a miss too. */
    char *longer = malloc((size_t)full + 16);
    memcpy(longer, whole, (size_t)full);
    memset(longer + full, 'x', 16);
    CHECK(write_file(entry, longer, (size_t)full + 16) == 0);
    free(longer);
    CHECK(load_how(path, 1e-3, &m) == KX_MESH_CACHE_MISS);
    kx_mesh_free(&m);
    CHECK(load_how(path, 1e-3, &m) == KX_MESH_CACHE_HIT);
    kx_mesh_free(&m);
    /* Another scale is another key. */
    CHECK(load_how(path, 2e-3, &m) == KX_MESH_CACHE_MISS);
    CHECK(m.nvert == ref.nvert && m.vert[0] == 2.0 * ref.vert[0]);
    kx_mesh_free(&m);
    free(whole);
    free(data);
    kx_mesh_free(&ref);
}

static const char cube_fmt[] =
    "v 0 0 0\nv %d 0 0\nv 0 30 0\nv %d 30 0\nv 0 0 40\nv %d 0 40\nv 0 30 40\nv %d 30 40\n"
    "f 1 3 4 2\nf 5 6 8 7\nf 1 2 6 5\nf 3 7 8 4\nf 1 5 7 3\nf 2 4 8 6\n";

static void test_no_stale_hit(void)
{
    char path[300], text[600];
    kx_mesh m;
    snprintf(path, sizeof path, "%s/cube.obj", tmpdir);
    int n = snprintf(text, sizeof text, cube_fmt, 20, 20, 20, 20);
    CHECK(write_file(path, text, (size_t)n) == 0);
    CHECK(load_how(path, 1e-3, &m) == KX_MESH_CACHE_MISS);
    kx_mesh_free(&m);
    CHECK(load_how(path, 1e-3, &m) == KX_MESH_CACHE_HIT);
    double xmax = 0;
    for (int i = 0; i < m.nvert; i++) if (m.vert[3 * i] > xmax) xmax = m.vert[3 * i];
    CHECK_NEAR(xmax, 0.020, 1e-9);
    kx_mesh_free(&m);
    /* Same name, same size, other content: the new mesh, never the old. */
    n = snprintf(text, sizeof text, cube_fmt, 25, 25, 25, 25);
    CHECK(write_file(path, text, (size_t)n) == 0);
    CHECK(load_how(path, 1e-3, &m) == KX_MESH_CACHE_MISS);
    xmax = 0;
    for (int i = 0; i < m.nvert; i++) if (m.vert[3 * i] > xmax) xmax = m.vert[3 * i];
    CHECK_NEAR(xmax, 0.025, 1e-9);
    kx_mesh_free(&m);
    /* The same bytes under a name kx_mesh_load refuses: refused, no hit. */
    char bin[300], err[512];
    snprintf(bin, sizeof bin, "%s/cube.bin", tmpdir);
    CHECK(write_file(bin, text, (size_t)n) == 0);
    int how = -1;
    CHECK(kx_mesh_load_cached(bin, 1e-3, &m, &how, err, sizeof err) == KX_BAD_INPUT);
    CHECK(strstr(err, "not a supported mesh file") != NULL);
    CHECK(m.vert == NULL);
    /* An open mesh: the same message as kx_mesh_load, and nothing stored. */
    int e0, t0, e1, t1;
    char cdir[4096];
    kx_mesh_cache_dir(cdir, sizeof cdir);
    count_dir(cdir, &e0, &t0);
    char open_path[300], msg_direct[512];
    snprintf(open_path, sizeof open_path, "%s/open.obj", tmpdir);
    const char *open_cube =
        "v 0 0 0\nv 20 0 0\nv 0 30 0\nv 20 30 0\nv 0 0 40\nv 20 0 40\nv 0 30 40\nv 20 30 40\n"
        "f 1 3 4 2\nf 5 6 8 7\nf 1 2 6 5\nf 3 7 8 4\nf 1 5 7 3\n";
    CHECK(write_file(open_path, open_cube, strlen(open_cube)) == 0);
    CHECK(kx_mesh_load(open_path, 1e-3, &m, msg_direct, sizeof msg_direct) == KX_BAD_INPUT);
    CHECK(kx_mesh_load_cached(open_path, 1e-3, &m, &how, err, sizeof err) == KX_BAD_INPUT);
    CHECK(strcmp(err, msg_direct) == 0);
    CHECK(strstr(err, "mesh is not closed") != NULL);
    count_dir(cdir, &e1, &t1);
    CHECK(e1 == e0 && t1 == 0);
    /* Missing file and directory: as kx_mesh_load. */
    CHECK(kx_mesh_load_cached("/nonexistent/kx/none.obj", 1e-3, &m, &how, err, sizeof err) == KX_BAD_INPUT);
    CHECK(strstr(err, "/nonexistent/kx/none.obj: cannot open") != NULL);
    CHECK(kx_mesh_load_cached(tmpdir, 1e-3, &m, &how, err, sizeof err) == KX_BAD_INPUT);
    CHECK(strstr(err, "is a directory") != NULL);
    remove(path);
    remove(bin);
    remove(open_path);
}

/* Eight workers start at the same moment on an empty cache. */
static void test_concurrent_workers(void)
{
    char cdir[4096], sub[300];
    snprintf(sub, sizeof sub, "%s/workers", tmpdir);
    setenv("XDG_CACHE_HOME", sub, 1);   /* not created yet: the store makes it */
    kx_mesh_cache_dir(cdir, sizeof cdir);
    int go[2];
    CHECK(pipe(go) == 0);
    pid_t pid[8];
    for (int w = 0; w < 8; w++) {
        pid[w] = fork();
        if (pid[w] == 0) {
            char c;
            close(go[1]);
            if (read(go[0], &c, 1) != 0) _exit(3);   /* wait for the start */
            const char *names[] = { "rod.obj", "tibia.obj", "coupler.obj" };
            int bad = 0;
            for (int i = 0; i < 3; i++) {
                char p[1024], err[512];
                kx_mesh m, ref;
                snprintf(p, sizeof p, "%s/meshes/%s", KX_ASSET_DIR, names[i]);
                if (kx_mesh_load_cached(p, 1e-3, &m, NULL, err, sizeof err) != 0) bad = 1;
                else if (kx_mesh_load(p, 1e-3, &ref, err, sizeof err) != 0 ||
                         !same_mesh(&m, &ref)) bad = 1;
                kx_mesh_free(&m);
                kx_mesh_free(&ref);
            }
            _exit(bad);
        }
    }
    close(go[0]);
    close(go[1]);   /* everyone starts */
    for (int w = 0; w < 8; w++) {
        int st = -1;
        CHECK(waitpid(pid[w], &st, 0) == pid[w]);
        CHECK(WIFEXITED(st) && WEXITSTATUS(st) == 0);
    }
    int e, t;
    count_dir(cdir, &e, &t);
    CHECK(e == 3);
    CHECK(t == 0);
    kx_mesh m;
    CHECK(load_how(KX_ASSET_DIR "/meshes/tibia.obj", 1e-3, &m) == KX_MESH_CACHE_HIT);
    kx_mesh_free(&m);
}

static void test_where(void)
{
    char dir[4096], home[300];
    snprintf(home, sizeof home, "%s/home", tmpdir);
    setenv("HOME", home, 1);
    setenv("XDG_CACHE_HOME", "relative/cache", 1);   /* ignored (XDG: absolute only) */
    CHECK(kx_mesh_cache_dir(dir, sizeof dir) == 0);
    char want[400];
    snprintf(want, sizeof want, "%s/.cache/kneexo", home);
    CHECK(strcmp(dir, want) == 0);
    unsetenv("XDG_CACHE_HOME");
    CHECK(kx_mesh_cache_dir(dir, sizeof dir) == 0 && strcmp(dir, want) == 0);
    kx_mesh m;
    CHECK(load_how(KX_ASSET_DIR "/meshes/rod.obj", 1e-3, &m) == KX_MESH_CACHE_MISS);
    kx_mesh_free(&m);
    CHECK(load_how(KX_ASSET_DIR "/meshes/rod.obj", 1e-3, &m) == KX_MESH_CACHE_HIT);
    kx_mesh_free(&m);
    /* No folder at all: every load imports, and succeeds. */
    unsetenv("HOME");
    CHECK(kx_mesh_cache_dir(dir, sizeof dir) == -1);
    CHECK(load_how(KX_ASSET_DIR "/meshes/rod.obj", 1e-3, &m) == KX_MESH_CACHE_OFF);
    kx_mesh_free(&m);
    /* A cache folder that cannot be made (a file in the way): still loads. */
    char file[300];
    snprintf(file, sizeof file, "%s/plainfile", tmpdir);
    CHECK(write_file(file, "x", 1) == 0);
    setenv("XDG_CACHE_HOME", file, 1);
    CHECK(load_how(KX_ASSET_DIR "/meshes/rod.obj", 1e-3, &m) == KX_MESH_CACHE_MISS);
    CHECK(m.nvert > 0);
    kx_mesh_free(&m);
}

int main(void)
{
    snprintf(tmpdir, sizeof tmpdir, "/tmp/kx_test_mesh_cache_XXXXXX");
    if (!mkdtemp(tmpdir)) { perror("mkdtemp"); return 1; }
    char cache[300];
    snprintf(cache, sizeof cache, "%s/cache", tmpdir);
    setenv("XDG_CACHE_HOME", cache, 1);
    test_hit_miss_corrupt();
    test_no_stale_hit();
    test_concurrent_workers();
    test_where();
    char cmd[400];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", tmpdir);
    if (system(cmd) != 0) fprintf(stderr, "could not remove %s\n", tmpdir);
    return TEST_DONE();
}
