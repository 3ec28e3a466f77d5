/* kx_log: a run directory written as the run goes, every failure an enum
** kx_status (issue 11, item 2): I/O for what the system refuses, bad input
** for an output folder whose path is too long. */
#include "kx_log.h"
#include "kx_base.h"
#include "kx_test.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

static int exists(const char *dir, const char *name)
{
    char p[1024];
    snprintf(p, sizeof p, "%s/%s", dir, name);
    return access(p, F_OK) == 0;
}

int main(void)
{
    char tmp[] = "/tmp/kx_test_log_XXXXXX";
    CHECK(mkdtemp(tmp) != NULL);
    char out[512], err[1024], dir[1024];
    snprintf(out, sizeof out, "%s/runs", tmp);

    /* a run directory, its files, run.json */
    kx_log *l = NULL;
    CHECK(kx_log_check_out(out, err, sizeof err) == KX_OK);
    CHECK(kx_log_open(out, "a session", "t_s,knee_deg", &l, dir, sizeof dir, err,
                      sizeof err) == KX_OK);
    CHECK(l != NULL && strncmp(dir, out, strlen(out)) == 0);
    CHECK(kx_log_sample(l, "0.000,1.0", err, sizeof err) == KX_OK);
    CHECK(kx_log_event(l, 0.0, "start", "walk", "a \"quoted\" detail", err, sizeof err) ==
          KX_OK);
    CHECK(kx_log_write_json(l, "{\"status\": \"incomplete\"}", err, sizeof err) == KX_OK);
    CHECK(exists(dir, "samples.csv") && exists(dir, "events.csv") && exists(dir, "run.json"));
    /* the run directory gone under the log: run.json cannot be written, I/O */
    char cmd[1200];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    CHECK(system(cmd) == 0);
    err[0] = 0;
    CHECK(kx_log_write_json(l, "{}", err, sizeof err) == KX_IO);
    CHECK(strstr(err, "run.json") != NULL);
    CHECK(kx_log_close(l, err, sizeof err) == KX_OK);   /* its open files still close */

    /* an output folder that is a regular file: I/O, with the path */
    char file[512];
    snprintf(file, sizeof file, "%s/plain", tmp);
    FILE *f = fopen(file, "w");
    CHECK(f != NULL);
    if (f) fclose(f);
    l = NULL;
    err[0] = 0;
    CHECK(kx_log_open(file, "s", "t_s", &l, dir, sizeof dir, err, sizeof err) == KX_IO);
    CHECK(l == NULL && strstr(err, "not a directory") != NULL);
    /* one under it cannot be made (ENOTDIR): I/O, with the system's reason */
    char under[600];
    snprintf(under, sizeof under, "%s/runs", file);
    err[0] = 0;
    CHECK(kx_log_open(under, "s", "t_s", &l, dir, sizeof dir, err, sizeof err) == KX_IO);
    CHECK(strstr(err, under) != NULL);

    /* an output folder too long for a run directory: bad input */
    char *lng = malloc(5000);
    CHECK(lng != NULL);
    if (lng) {
        memset(lng, 'x', 4999);
        lng[0] = '/';
        lng[4999] = 0;
        err[0] = 0;
        CHECK(kx_log_check_out(lng, err, sizeof err) == KX_BAD_INPUT);
        CHECK(strstr(err, "path too long") != NULL);
        free(lng);
    }

    snprintf(cmd, sizeof cmd, "rm -rf '%s'", tmp);
    CHECK(system(cmd) == 0);
    return TEST_DONE();
}
