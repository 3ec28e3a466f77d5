/*
** bench_session — issue 4's benchmark: the 30-minute session with the limb
** load (bench/session_30min.yaml) simulated at the default settings with its
** full log (samples.csv at 200 Hz, events, run.json) into a temporary
** folder.  Reports wall time, real-time factor and peak memory (max RSS).
** Median of 3 runs.  Targets: >= 100x real time (<= 18 s), <= 50 MB.
** One process, one thread: one core.
*/
#include "kx_bench.h"
#include "kx_clock.h"
#include "kx_cmd.h"
#include "kx_session.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <time.h>
#include <unistd.h>

int main(int argc, char **argv)
{
    const char *script = argc > 1 ? argv[1] : KX_ASSET_DIR "/../bench/session_30min.yaml";
    int runs = argc > 2 ? atoi(argv[2]) : 3;
    if (runs < 1) runs = 1;
    char out[] = "/tmp/kx_bench_session.XXXXXX";
    if (!mkdtemp(out)) { perror("mkdtemp"); return 1; }
    double wall[16], simulated = 0;
    if (runs > 16) runs = 16;
    for (int r = 0; r < runs; r++) {
        kx_session s;
        char err[1024];
        double t0 = kx_clock_s();
        if (kx_session_load(script, &s, err, sizeof err) != 0) {
            fprintf(stderr, "bench_session: %s\n", err);
            return 1;
        }
        simulated = s.script.total_s;
        int rc = kx_cmd_run_session("bench", &s, out, 1, s.script.output.log_rate_hz, NULL, 0);
        wall[r] = kx_clock_s() - t0;
        kx_session_free(&s);
        if (rc != 0) { fprintf(stderr, "bench_session: run failed (%d)\n", rc); return 1; }
    }
    struct rusage ru;
    getrusage(RUSAGE_SELF, &ru);
    kx_bench_sort(wall, (size_t)runs);
    double med = wall[runs / 2];
    printf("session %.0f s simulated with its log: median %.2f s wall (min %.2f, max %.2f, "
           "%d runs) = %.0fx real time [target >= 100x, <= 18 s]; peak memory %.1f MB "
           "[target <= 50 MB]\n", simulated, med, wall[0], wall[runs - 1], runs,
           simulated / med, ru.ru_maxrss / 1024.0);
    char cmd[256];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", out);
    if (system(cmd) != 0) fprintf(stderr, "bench_session: could not remove %s\n", out);
    return 0;
}
