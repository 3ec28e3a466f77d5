/*
** kx_keys — every key of a session script, declared once (issue 11, "declare
** once"; the model is Redis' standardConfig table).  One row per key: its
** section, name, type, unit, bounds, default, what is accepted, and where
** its value goes.  From this table
**   - the script parser (kx_script*.c) takes each mapping's allowed keys
**     (kx_keys_allowed) and each number's, integer's and bool's bounds and
**     default (kx_keys_get_number, _int, _bool; a row missing is an error);
**   - unknown keys get a "did you mean" from the same names (kx_yaml);
**   - `kneexo keys --markdown` prints the key tables that sessions/README.md
**     carries (kx_keys_markdown; tests/cli/keys.sh diffs the two).
** The row type and what works on any table are io/kx_keytab.h (the model
** file's keys are a table of the same rows, io/kx_model_file.c).
**
** Extending (e.g. a new `patient:` key): add one row to the table in
** kx_keys.c, in the section's order as documented, with
**     { "patient", "effort_pct", KX_KEY_NUMBER, "%", KX_BOUND_..., or -1 with
**       lo/hi given in the row, "0", NULL, "kx_script.patient.effort (0..1)",
**       "notes" },
** then read it in the parser with kx_keys_get_number(map, "patient",
** "effort_pct", ...) (bounds and default come from the row), and re-run
** `kneexo keys --markdown` into sessions/README.md between its markers.
** Sections: "" (top level), "patient", "passive" and "spasticity" (the
** patient's), "device", "design", "output", "initial", "thigh", "impedance",
** "phases" (each item of the list); a new section is a new string in
** kx_keys.c's sections[] (in the documented order) with its title.
*/
#ifndef KX_KEYS_H
#define KX_KEYS_H

#include <stddef.h>
#include "kx_base.h"
#include "kx_keytab.h"
#include "kx_yaml.h"

/* patient.id: at most this many letters, digits, '-', '_' (kx_script). */
#define KX_SCRIPT_PATIENT_ID_MAX 32
/* The impedance defaults (the first impedance of a session), N m/rad and
** N m s/rad: their rows' defaults. */
#define KX_CTL_STIFFNESS_DEFAULT 300.0
#define KX_CTL_DAMPING_DEFAULT 1.5

/* The defaults of output.size and output.camera (text rows: their
** documented default is made from these). */
#define KX_OUTPUT_WIDTH_DEFAULT 1280
#define KX_OUTPUT_HEIGHT_DEFAULT 720
#define KX_OUTPUT_CAMERA_DEFAULT KX_CAM_SIDE_NAME   /* kx_base.h */

/* The whole table and its length. */
const kx_key *kx_keys_table(size_t *n);

/* The row of section.name, or NULL. */
const kx_key *kx_keys_find(const char *section, const char *name);

/* The keys of a section as a NULL-terminated list for kx_yaml_map_check_keys
** (static storage, built once; never NULL). */
const char *const *kx_keys_allowed(const char *section);

/* The keys of a section a phase may set (rows flagged KX_KEYF_PER_PHASE:
** a phase's `patient:` mapping and its passive/spasticity), the same form. */
const char *const *kx_keys_allowed_phase(const char *section);

/* The bounds of a number row (from kx_bounds or the row). */
void kx_keys_bounds(const kx_key *k, double *lo, double *hi, int *yaml_bounds);

/*
** map[name] as a number inside the row's bounds (section.name must be a
** number row): a missing key gives def (have_default) or the row's default
** (when the row is not required), else an error.  Messages as kx_yaml's.
*/
int kx_keys_get_number(const kx_yaml_node *map, const char *section, const char *name,
                       int have_default, double def, double *out, char *err, size_t errsz);
/* map[name] as an integer inside the row's bounds, the row's default when
** missing (a required row: an error). */
int kx_keys_get_int(const kx_yaml_node *map, const char *section, const char *name, long *out,
                    char *err, size_t errsz);
/* map[name] as true | false: a missing key gives def (have_default) or the
** row's default. */
int kx_keys_get_bool(const kx_yaml_node *map, const char *section, const char *name,
                     int have_default, int def, int *out, char *err, size_t errsz);
/* The node alone (for a value the caller found), inside the row's bounds. */
int kx_keys_number(const kx_yaml_node *node, const char *section, const char *name,
                   double *out, char *err, size_t errsz);

/*
** The key tables in Markdown, one per section (the text sessions/README.md
** carries between "<!-- keys:begin -->" and "<!-- keys:end -->").  Returns
** a malloc'd NUL-terminated string (NULL when out of memory).
*/
char *kx_keys_markdown(void);

#endif
