/*
** kx_base — what every layer shares (physics <- io <- sessions <- render,
** report <- app): pi, the status of a fallible function (enum kx_status;
** the process exit codes are app/'s, kx_cmd.h), the camera names, small
** numerics.
*/
#ifndef KX_BASE_H
#define KX_BASE_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Pi and the degree in radians, declared once (files and flags speak
** degrees, the physics radians). */
#define KX_PI 3.14159265358979323846
#define KX_DEG (KX_PI / 180.0)
/* A macro's value as a string literal: KX_STR(KX_NJOINT) is "9". */
#define KX_STR_(x) #x
#define KX_STR(x) KX_STR_(x)

/* The one error vocabulary below app/ (issue 11, item 2): what a fallible
** function's failure was, with its message in the caller's err buffer.
** Only app/ maps it to an exit code (kx_cmd_exit_code).  A run's outcome
** (complete, stopped, interrupted) is not a status: enum kx_run_status. */
enum kx_status {
    KX_OK = 0,
    KX_BAD_INPUT = 1,         /* the input (a file, a flag, a value) is refused */
    KX_IO = 2,                /* reading or writing failed */
    KX_INTERNAL = 3           /* anything else: a solve, memory, a bug */
};
/* Whether every character of s is an ASCII letter, a digit or one of extra
** (names: file names, drive names, patient ids, column names); "" passes. */
int kx_chars_ok(const char *s, const char *extra);

/* "ok", "bad input", "I/O failure", "internal failure". */
const char *kx_status_name(int status);

/* The render cameras, by name in scripts (output: camera:) and flags
** (--camera); declared once here for sessions/ and render/. */
enum kx_camera { KX_CAM_SIDE, KX_CAM_FRONT, KX_CAM_THREE_QUARTER, KX_NCAM };
#define KX_CAM_SIDE_NAME "side"
#define KX_CAM_FRONT_NAME "front"
#define KX_CAM_THREE_QUARTER_NAME "three-quarter"
/* for usage lines and documentation: "side|front|three-quarter" and
** "`side`, `front`, `three-quarter`" */
#define KX_CAM_NAMES_BAR KX_CAM_SIDE_NAME "|" KX_CAM_FRONT_NAME "|" KX_CAM_THREE_QUARTER_NAME
#define KX_CAM_NAMES_MD "`" KX_CAM_SIDE_NAME "`, `" KX_CAM_FRONT_NAME "`, `" \
                        KX_CAM_THREE_QUARTER_NAME "`"
extern const char *const kx_camera_name[KX_NCAM];   /* the names above, by enum */
/* Camera id by name, or -1. */
int kx_camera_parse(const char *name);
/* The camera names for a message, "side, front, three-quarter", into buf. */
void kx_camera_list(char *buf, size_t bufsz);

/* The one message formatter of fallible functions: printf into err (errsz
** bytes; err NULL or errsz 0: nothing written); returns -1, so that
** "return kx_fail(err, errsz, ...);" reports and fails in one statement. */
int kx_fail(char *err, size_t errsz, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;
/* The same returning status (an enum kx_status), for the functions that
** return one: "return kx_fail_as(KX_IO, err, errsz, ...);". */
int kx_fail_as(int status, char *err, size_t errsz, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 4, 5)))
#endif
    ;

/* The quintic smoothstep 10x^3 - 15x^4 + 6x^5 (0 at 0, 1 at 1, first and
** second derivatives 0 at both ends); not clamped: x in [0, 1].  Inline:
** the motion law evaluates it every step. */
static inline double kx_smoothstep5(double x)
{
    return x * x * x * (10.0 + x * (-15.0 + 6.0 * x));
}

/* An angle wrapped into (-pi, pi], rad (a non-finite angle unchanged). */
double kx_wrap_angle(double a);

/*
** Solves A x = b (n x n, row i of A at A + i * stride) by Gaussian
** elimination with partial pivoting; A and b are overwritten.  Returns 0,
** or -1 when a pivot is not above tiny (singular).
*/
int kx_solve_dense(int n, int stride, double *A, double *b, double *x, double tiny);

#ifdef __cplusplus
}
#endif

#endif
