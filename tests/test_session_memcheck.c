/* Runs the paper's session end to end through the same code as `kneexo
** run` (script, model, Bullet, reference, log, run.json) into a temporary
** folder and checks the run directory.  Links no rendering, so
** tests/cli/valgrind.sh can run it under valgrind memcheck. */
#include "kx_test.h"
#include "kx_cmd.h"
#include "kx_session.h"

#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

int main(int argc, char **argv)
{
    const char *script = argc > 1 ? argv[1] : NULL;
    char out[] = "/tmp/kx_memcheck.XXXXXX";
    if (!mkdtemp(out)) { perror("mkdtemp"); return 1; }
    kx_session s;
    char err[1024], dir[1024];
    CHECK(kx_session_load(script, &s, err, sizeof err) == 0);
    int rc = kx_cmd_run_session("memcheck", &s, out, 1, s.script.output.log_rate_hz,
                                dir, sizeof dir);
    CHECK(rc == 0);
    kx_session_free(&s);
    const char *files[] = { "samples.csv", "events.csv", "run.json" };
    for (int i = 0; i < 3; i++) {
        char p[1200];
        struct stat st;
        snprintf(p, sizeof p, "%s/%s", dir, files[i]);
        CHECK(stat(p, &st) == 0 && st.st_size > 0);
        unlink(p);
    }
    rmdir(dir);
    rmdir(out);
    return TEST_DONE();
}
