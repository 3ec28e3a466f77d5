/*
** A gait CSV path in a script given as a buffer resolves against the
** folder of the buffer's name, as for a file (issue 10, item 4), whatever
** the current folder; kx_script_load_text resolves against the folder it
** is given (a replay: the one the run recorded); gait_base is absolute.
*/
#define _XOPEN_SOURCE 700
#include "kx_test.h"
#include "kx_script.h"

#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

int main(void)
{
    kx_model_spec spec;
    kx_model_spec_default(&spec);
    char dir[] = "/tmp/kx_gaitpath_XXXXXX", other[] = "/tmp/kx_gaitother_XXXXXX";
    char err[2048], csv[256], real[4096];
    if (!mkdtemp(dir) || !mkdtemp(other)) { perror("mkdtemp"); return 1; }
    snprintf(csv, sizeof csv, "%s/ok.csv", dir);
    FILE *f = fopen(csv, "w");
    if (!f) { perror(csv); return 1; }
    fputs("cycle_pct,knee_deg\n0,5\n25,30\n50,60\n75,30\n100,5\n", f);
    fclose(f);
    const char *yaml = "session: g\ngait: ok.csv\nphases:\n  - {cycles: 1, cycle_s: 2}\n";
    char name[256];
    snprintf(name, sizeof name, "%s/s.yaml", dir);
    /* from another folder, where no ok.csv exists */
    CHECK(chdir(other) == 0);
    kx_script s;
    int rc = kx_script_load_buffer(yaml, strlen(yaml), name, &spec, &s, err, sizeof err);
    CHECK(rc == 0);
    if (rc != 0) fprintf(stderr, "%s\n", err);
    if (rc == 0) {
        CHECK(s.gait_is_file);
        CHECK(strcmp(s.gait, csv) == 0);
        CHECK(realpath(dir, real) && strcmp(s.gait_base, real) == 0);
        kx_script_free(&s);
    }
    /* a bare name: the current folder (which has no ok.csv: refused) */
    CHECK(kx_script_load_buffer(yaml, strlen(yaml), "s.yaml", &spec, &s, err, sizeof err) != 0);
    CHECK(strstr(err, "ok.csv") != NULL);
    /* an explicit folder */
    rc = kx_script_load_text(yaml, strlen(yaml), "run.json (script)", dir, &spec, &s, err,
                             sizeof err);
    CHECK(rc == 0);
    if (rc == 0) {
        CHECK(strcmp(s.gait, csv) == 0);
        kx_script_free(&s);
    }
    unlink(csv);
    rmdir(dir);
    rmdir(other);
    return TEST_DONE();
}
