/*
** kx_session_set — a session loaded from a script file with --set
** overrides (studies/kx_override.h): the overrides applied to the document,
** the effective script parsed and checked as if it were the file, every
** message naming the file's location or the --set that wrote the value.
*/
#ifndef KX_SESSION_SET_H
#define KX_SESSION_SET_H

#include <stddef.h>
#include "kx_override.h"
#include "kx_session.h"

/* Like kx_session_load(path) with n overrides (n = 0: exactly
** kx_session_load).  KX_OK, or an enum kx_status with the message (as
** kx_session_load's; a refused --set is bad input); kx_session_free in
** either case. */
int kx_session_load_set(const char *path, const kx_override *ov, int n, kx_session *s,
                        char *err, size_t errsz);

/* The first half of kx_session_load_set: the script parsed with the
** overrides, every value checked against its key's bounds (and the script's
** own rules), without the model, the patient scaling, the design's linkage
** or the checks of kx_session_prepare.  KX_OK, or an enum kx_status with
** the message; kx_session_free in either case. */
int kx_session_check_set(const char *path, const kx_override *ov, int n, kx_session *s,
                         char *err, size_t errsz);

#endif
