/*
** kx_fuzz_util — helpers shared by the libFuzzer targets in fuzz/: a
** private temporary directory for loaders that only read files, the
** element meshes and model spec loaded once from the repository's assets,
** and a check that a refusal left a message.
*/
#ifndef KX_FUZZ_UTIL_H
#define KX_FUZZ_UTIL_H

#include <stddef.h>
#include <stdint.h>
#include "kx_mesh.h"
#include "kx_model.h"

/*
** Writes data to NAME inside this process's temporary directory (made once
** under $TMPDIR, /dev/shm or /tmp, removed at exit) and returns its path
** (a static buffer).  Aborts if the file cannot be written: the target
** cannot test anything then.
*/
const char *kx_fuzz_file(const char *name, const uint8_t *data, size_t size);

/* The model file and the element meshes of KX_ASSET_DIR, loaded once
** (abort on failure). */
const kx_model_spec *kx_fuzz_spec(void);
const kx_mesh *kx_fuzz_meshes(void);

/* Aborts (a finding) unless err holds a non-empty NUL-terminated message. */
void kx_fuzz_expect_message(const char *err, size_t errsz, const char *what);

/* Aborts with a message: a property that must hold did not. */
void kx_fuzz_fail(const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 1, 2), noreturn))
#endif
    ;

#endif
