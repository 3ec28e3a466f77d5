/*
** kx_golden — writing golden logs (what they hold: kx_compare.h), and the
** run.json reader that compare and the writer share.
*/
#ifndef KX_GOLDEN_H
#define KX_GOLDEN_H

#include <stddef.h>
#include "kx_runread.h"

struct cJSON;

/* The parts of run.json that a golden keeps, in order. */
#define KX_GOLDEN_NRESULT 7
extern const char *const kx_golden_result_keys[KX_GOLDEN_NRESULT];

/* d's run.json parsed (a JSON object; cJSON_Delete it), or NULL with
** "DIR/run.json: missing or unreadable" or "DIR/run.json:LINE: not valid
** JSON" in err. */
struct cJSON *kx_run_json_parse(const kx_run_data *d, char *err, size_t errsz);

/*
** Writes the golden log of the run in run_dir into golden_dir (created if
** missing; its three files replaced): every `every`-th sample row and the
** last.  Returns a kx_status with the reason: KX_BAD_INPUT for a target
** that is no golden folder or a path that leads nowhere, KX_IO for a folder
** or disk that refuses, the reader's status for the run.  golden_dir must pass
** kx_golden_target_check first (checked here; nothing is written otherwise).
*/
/*
** How a golden folder is recognised (issue 10, item 1: a golden is never
** written into a run directory or any other folder):
**   - a path that does not exist (a new golden folder), or
**   - an existing directory holding nothing but samples.csv, events.csv,
**     run.json (and ".NAME.XXXXXX" temporaries of an interrupted write),
**     whose run.json, if present, is a golden's: a JSON object with a
**     "golden" object carrying "every" (a run's run.json never has one).
** Returns KX_OK when golden_dir may be written; KX_BAD_INPUT when it is not
** a golden folder or its path leads nowhere; KX_IO when the folder cannot
** be looked at or listed (one that refuses to be read, a failing disk); its
** run.json, when present, with the reader's status (kx_read_regular_st: a
** run.json that may not be opened is bad input, a failed read I/O).
*/
int kx_golden_target_check(const char *golden_dir, char *err, size_t errsz);

/* Writes a golden of run_dir (every every-th sample, its events, its
** results) into golden_dir.  Returns a kx_status: KX_BAD_INPUT for a
** refused target or a run directory that does not read, KX_IO when the
** disk or the folder refuses the write, KX_INTERNAL out of memory. */
int kx_golden_write(const char *run_dir, const char *golden_dir, int every,
                    char *err, size_t errsz);

#endif
