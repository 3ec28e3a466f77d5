/*
** kneexo report — self-contained HTML pages (report/kx_report.h).
**
**   kneexo report RUN_DIR [--out FILE.html]          one run
**   kneexo report RUN_A RUN_B [...] [--out FILE.html] a comparison
**   kneexo report --patient ID --runs DIR [--out FILE.html]
**   kneexo report STUDY_DIR [--out FILE.html]         a study (report/kx_report_study.h)
**
** Default output: RUN_DIR/report.html for one run, compare.html in the
** current folder for a comparison, patient-ID.html for a patient,
** STUDY_DIR/report.html for a study (a folder holding study.sqlite and no
** samples.csv).  Prints the file written; a line of sizes and timings on
** stderr unless --quiet.
*/
#include "kx_cmd.h"
#include "kx_script.h"
#include "kx_path.h"
#include "kx_report.h"
#include "kx_report_study.h"

#include <stdio.h>
#include <string.h>
#include <sys/stat.h>

static const char usage[] =
    "usage: kneexo report RUN_DIR [--out FILE.html] [--quiet]\n"
    "       kneexo report RUN_A RUN_B [...] [--out FILE.html] [--quiet]\n"
    "       kneexo report --patient ID --runs DIR [--out FILE.html] [--quiet]\n"
    "       kneexo report STUDY_DIR [--out FILE.html] [--quiet]\n";

/* 1 if DIR/NAME is a regular file, 0 if not, -1 if the path does not fit
** (message in err). */
static int is_file(const char *dir, const char *name, char *err, size_t errsz)
{
    char p[KX_PATH_MAX];
    struct stat st;
    if (kx_path_fmt(p, sizeof p, err, errsz, "%s/%s", dir, name) != 0) return -1;
    return stat(p, &st) == 0 && S_ISREG(st.st_mode);
}

/* A patient id is a pseudonymous key (kx_script.h): letters, digits, '-', '_'. */
static int check_id(const char *id, char *err, size_t errsz)
{
    size_t n = strlen(id);
    if (n < 1 || n > KX_SCRIPT_PATIENT_ID_MAX) {
        snprintf(err, errsz, "--patient: '%.40s' must be 1 to %d characters", id,
                 KX_SCRIPT_PATIENT_ID_MAX);
        return -1;
    }
    if (!kx_script_patient_id_chars_ok(id)) {
        snprintf(err, errsz, "--patient: '%.40s': only letters, digits, '-' and '_'", id);
        return -1;
    }
    return 0;
}

int kx_cmd_report(int argc, char **argv)
{
    const char *pos[KX_REPORT_MAX_RUNS + 1];
    int npos = 0, quiet = 0;
    const char *out = NULL, *patient = NULL, *runs = NULL;
    char err[KX_MSG_MAX];
    for (int i = 0; i < argc; i++) {
        const char *a = argv[i], *v = i + 1 < argc ? argv[i + 1] : NULL;
        if (!strcmp(a, "--out") || !strcmp(a, "--patient") || !strcmp(a, "--runs")) {
            if (!v || !*v) {
                snprintf(err, sizeof err, "%s: missing value\n%s", a, usage);
                return kx_cmd_fail("report", KX_EXIT_USAGE, err);
            }
            if (a[2] == 'o') out = v; else if (a[2] == 'p') patient = v; else runs = v;
            i++;
        } else if (!strcmp(a, "--quiet")) {
            quiet = 1;
        } else if (!strcmp(a, "-h") || !strcmp(a, "--help")) {
            fputs(usage, stdout);
            return kx_cmd_finish_stdout("report");
        } else if (a[0] == '-' && a[1]) {
            snprintf(err, sizeof err, "unknown option '%.100s'\n%s", a, usage);
            return kx_cmd_fail("report", KX_EXIT_USAGE, err);
        } else if (npos < KX_REPORT_MAX_RUNS) {
            pos[npos++] = a;
        } else {
            snprintf(err, sizeof err, "at most %d runs in one comparison", KX_REPORT_MAX_RUNS);
            return kx_cmd_fail("report", KX_EXIT_USAGE, err);
        }
    }
    if (out) {
        size_t n = strlen(out);
        if (n < 5 || (strcmp(out + n - 5, ".html") && strcmp(out + n - 4, ".htm")))
            return kx_cmd_fail("report", KX_EXIT_USAGE, "--out: the file must end in .html");
    }
    kx_report_stats st;
    int rc;
    char def[KX_PATH_MAX];
    if (patient || runs) {
        if (!patient || !runs || npos) {
            snprintf(err, sizeof err, "--patient ID and --runs DIR go together, without run folders\n%s", usage);
            return kx_cmd_fail("report", KX_EXIT_USAGE, err);
        }
        if (check_id(patient, err, sizeof err) != 0) return kx_cmd_fail("report", KX_EXIT_USAGE, err);
        if (!out) {
            if (kx_path_fmt(def, sizeof def, err, sizeof err, "patient-%s.html", patient) != 0)
                return kx_cmd_fail("report", KX_EXIT_USAGE, err);
            out = def;
        }
        rc = kx_report_patient(patient, runs, out, &st, err, sizeof err);
    } else if (npos == 0) {
        snprintf(err, sizeof err, "expected RUN_DIR\n%s", usage);
        return kx_cmd_fail("report", KX_EXIT_USAGE, err);
    } else if (npos == 1) {
        int has_samples = is_file(pos[0], "samples.csv", err, sizeof err);
        int has_study = has_samples < 0 ? -1 : is_file(pos[0], "study.sqlite", err, sizeof err);
        if (has_samples < 0 || has_study < 0) return kx_cmd_fail("report", KX_EXIT_USAGE, err);
        if (!out) {
            if (kx_path_fmt(def, sizeof def, err, sizeof err, "%s/report.html", pos[0]) != 0)
                return kx_cmd_fail("report", KX_EXIT_USAGE, err);
            out = def;
        }
        if (!has_samples && has_study) {
            rc = kx_report_study(pos[0], out, &st, err, sizeof err);
            if (rc == 0) {
                printf("%s\n", out);
                if (!quiet)
                    fprintf(stderr, "report: %.2f MB, a study of %d variants; read %.2f s, "
                            "build %.2f s, write %.2f s\n", st.bytes / 1e6, st.runs, st.read_s,
                            st.build_s, st.write_s);
                return kx_cmd_finish_stdout("report");
            }
        } else
            rc = kx_report_run(pos[0], out, &st, err, sizeof err);
    } else {
        if (!out) out = "compare.html";
        rc = kx_report_compare(npos, pos, out, &st, err, sizeof err);
    }
    if (rc != KX_OK)
        return kx_cmd_fail("report", kx_cmd_exit_code(rc), err);
    printf("%s\n", out);
    if (!quiet)
        fprintf(stderr, "report: %.2f MB (video %.2f MB), %d run%s, %ld samples, %d cycles "
                "(%d full) in the first, %d series; read %.2f s, build %.2f s, write %.2f s\n",
                st.bytes / 1e6, st.video_bytes / 1e6, st.runs, st.runs == 1 ? "" : "s",
                st.samples, st.cycles, st.full_cycles, st.series, st.read_s, st.build_s,
                st.write_s);
    return kx_cmd_finish_stdout("report");
}
