/* kx_file: atomic replacement through mkstemp + rename (issue 10, item 2). */
#include "kx_file.h"
#include "kx_model_file.h"
#include "kx_png.h"
#include "kx_yaml.h"
#include "kx_test.h"
#include "kx_base.h"

#include <dirent.h>
#include <errno.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

static char dir[256];

/* dir/name in a buffer of its own (16 are plenty for this test). */
static char *path_in(const char *name)
{
    static char pool[16][512];
    static int used;
    char *p = pool[used < 15 ? used++ : 15];
    snprintf(p, sizeof pool[0], "%s/%s", dir, name);
    return p;
}

static void put(const char *path, const char *text)
{
    FILE *f = fopen(path, "w");
    if (f) { fputs(text, f); fclose(f); }
}

static int same(const char *path, const char *text)
{
    FILE *f = fopen(path, "r");
    if (!f) return 0;
    char buf[256];
    size_t n = fread(buf, 1, sizeof buf - 1, f);
    fclose(f);
    buf[n] = 0;
    return !strcmp(buf, text);
}

static int entries(void)
{
    DIR *d = opendir(dir);
    int n = 0;
    struct dirent *e;
    while (d && (e = readdir(d)))
        if (strcmp(e->d_name, ".") && strcmp(e->d_name, "..")) n++;
    if (d) closedir(d);
    return n;
}

int main(void)
{
    char err[512];
    snprintf(dir, sizeof dir, "%s/kxfile.XXXXXX", getenv("TMPDIR") ? getenv("TMPDIR") : "/tmp");
    if (!mkdtemp(dir)) { perror("mkdtemp"); return 1; }
    mode_t um = umask(022);
    umask(um);

    /* A new file: contents, mode 0666 less the umask, nothing else left. */
    const char *a = path_in("a.txt");
    CHECK(kx_file_write_atomic(a, "hello\n", 6, 1, err, sizeof err) == 0);
    CHECK(same(a, "hello\n"));
    struct stat st;
    CHECK(stat(a, &st) == 0 && (st.st_mode & 0777) == (0666 & ~um));
    CHECK(entries() == 1);

    /* Replacing: the old contents gone, still one entry. */
    CHECK(kx_file_write_atomic(a, "again\n", 6, 0, err, sizeof err) == 0);
    CHECK(same(a, "again\n"));
    CHECK(entries() == 1);

    /* Symlinks planted at every name the old code used (NAME.tmp, NAME.tmpPID,
    ** NAME.partPID) point at a victim that must stay untouched. */
    const char *victim = path_in("victim");
    put(victim, "precious\n");
    char old[3][64];
    snprintf(old[0], sizeof old[0], "b.png.tmp%ld", (long)getpid());
    snprintf(old[1], sizeof old[1], "b.png.part%ld", (long)getpid());
    snprintf(old[2], sizeof old[2], "b.png.tmp");
    for (int i = 0; i < 3; i++) CHECK(symlink(victim, path_in(old[i])) == 0);
    const char *b = path_in("b.png");
    CHECK(kx_file_write_atomic(b, "png?", 4, 0, err, sizeof err) == 0);
    CHECK(same(b, "png?"));
    CHECK(same(victim, "precious\n"));

    /* A target that is itself a symlink: the link is replaced by the new
    ** file, the file it pointed to is not written through. */
    const char *c = path_in("c.csv");
    CHECK(symlink(victim, c) == 0);
    CHECK(kx_file_write_atomic(c, "new\n", 4, 0, err, sizeof err) == 0);
    CHECK(lstat(c, &st) == 0 && S_ISREG(st.st_mode));
    CHECK(same(c, "new\n") && same(victim, "precious\n"));

    /* The temporary: beside the target, hidden, unpredictable, exclusive. */
    kx_file_replace r1, r2;
    CHECK(kx_file_replace_begin(&r1, a, err, sizeof err) == 0);
    CHECK(kx_file_replace_begin(&r2, a, err, sizeof err) == 0);
    CHECK(r1.tmp && r2.tmp && strcmp(r1.tmp, r2.tmp) != 0);
    CHECK(!strncmp(r1.tmp, dir, strlen(dir)) && strstr(r1.tmp, "/.a.txt.") != NULL);
    CHECK(lstat(r1.tmp, &st) == 0 && S_ISREG(st.st_mode) && st.st_size == 0);
    /* abort: the temporary gone, the target untouched */
    char t1[512];
    snprintf(t1, sizeof t1, "%s", r1.tmp);
    CHECK(kx_file_replace_write(&r1, "junk", 4, err, sizeof err) == 0);
    kx_file_replace_abort(&r1);
    CHECK(r1.tmp == NULL && access(t1, F_OK) != 0);
    CHECK(same(a, "again\n"));
    kx_file_replace_abort(&r1);            /* twice is harmless */
    /* through a stream */
    FILE *f = kx_file_replace_stream(&r2, err, sizeof err);
    CHECK(f != NULL);
    if (f) fputs("streamed\n", f);
    CHECK(kx_file_replace_commit(&r2, 1, err, sizeof err) == 0);
    CHECK(same(a, "streamed\n"));

    /* Refusals: a device, a folder, a name ending in '/', a missing folder. */
    errno = 0;
    CHECK(kx_file_write_atomic("/dev/null", "x", 1, 0, err, sizeof err) == KX_IO);
    CHECK(errno == EEXIST && strstr(err, "not a regular file"));
    CHECK(kx_file_write_atomic(dir, "x", 1, 0, err, sizeof err) == KX_IO);
    CHECK(kx_file_write_atomic(path_in("sub/"), "x", 1, 0, err, sizeof err) == KX_IO);
    CHECK(kx_file_write_atomic(path_in("nosuch/x"), "x", 1, 0, err, sizeof err) == KX_IO);
    CHECK(strstr(err, "nosuch/x") != NULL);

    /* A failed write (a full device as the temporary's home cannot be made
    ** here, so: a closed descriptor) removes the temporary, keeps the target. */
    kx_file_replace r3;
    CHECK(kx_file_replace_begin(&r3, a, err, sizeof err) == 0);
    char t3[512];
    snprintf(t3, sizeof t3, "%s", r3.tmp);
    close(r3.fd);
    CHECK(kx_file_replace_write(&r3, "x", 1, err, sizeof err) == KX_IO);
    CHECK(kx_file_replace_commit(&r3, 0, err, sizeof err) == KX_IO);
    CHECK(access(t3, F_OK) != 0 && same(a, "streamed\n"));

    /* Reading a whole file: contents and length; anything but a regular
    ** file refused (a FIFO without blocking); the size bound. */
    char *buf = NULL;
    size_t len = 0;
    CHECK(kx_file_read_all(a, 1 << 20, &buf, &len, err, sizeof err) == 0);
    CHECK(buf && len == 9 && !strcmp(buf, "streamed\n"));
    free(buf);
    CHECK(kx_file_read_all(a, 4, &buf, &len, err, sizeof err) == KX_BAD_INPUT && buf == NULL);
    CHECK(strstr(err, "too large") != NULL);
    CHECK(kx_file_read_all("/dev/null", 1 << 20, &buf, &len, err, sizeof err) == KX_BAD_INPUT);
    CHECK(strstr(err, "not a regular file") != NULL);
    const char *fifo = path_in("fifo");
    CHECK(mkfifo(fifo, 0600) == 0);
    CHECK(kx_file_read_all(fifo, 1 << 20, &buf, &len, err, sizeof err) == KX_BAD_INPUT);
    CHECK(strstr(err, "not a regular file") != NULL);
    unlink(fifo);
    CHECK(kx_file_read_all(path_in("nosuch"), 10, &buf, &len, err, sizeof err) == KX_BAD_INPUT);

    /* One vocabulary across io/ (kx_base.h): what the input is refused for
    ** is KX_BAD_INPUT, what the system fails to do is KX_IO. */
    kx_yaml_doc doc;
    CHECK(kx_yaml_load_file(path_in("nosuch.yaml"), &doc, err, sizeof err) == KX_BAD_INPUT);
    CHECK(strstr(err, "cannot open") != NULL);
    kx_model_spec spec;
    CHECK(kx_model_file_load(dir, &spec, err, sizeof err) == KX_BAD_INPUT);
    CHECK(strstr(err, "is a directory") != NULL);
    CHECK(kx_model_file_load(a, &spec, err, sizeof err) == KX_BAD_INPUT);   /* not YAML */
    unsigned char px[16] = { 0 };
    CHECK(kx_png_write(path_in("a.txt/x.png"), px, 2, 2, err, sizeof err) == KX_IO);
    CHECK(strstr(err, "Not a directory") != NULL);
    CHECK(kx_file_write_atomic(path_in("nosuch/y"), "y", 1, 0, err, sizeof err) == KX_IO);
    CHECK(!strcmp(kx_status_name(KX_IO), "I/O failure") &&
          !strcmp(kx_status_name(KX_BAD_INPUT), "bad input"));

    int n = entries();
    CHECK(n == 7);    /* a.txt, victim, b.png, 3 planted links, c.csv */
    if (n != 7) fprintf(stderr, "entries: %d\n", n);

    char cmd[300];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    if (system(cmd) != 0) fprintf(stderr, "cleanup failed\n");
    return TEST_DONE();
}
