/*
** kx_base — what every layer shares (physics <- io <- sessions <- render,
** report <- app).  For now the process exit codes that library functions
** still return (issue 11, item 2 replaces them by a status below app/).
*/
#ifndef KX_BASE_H
#define KX_BASE_H

enum {
    KX_EXIT_OK = 0,
    KX_EXIT_INTERNAL = 1,     /* internal failure or a failed comparison */
    KX_EXIT_USAGE = 2,        /* bad input or usage */
    KX_EXIT_SAFETY = 3,       /* a safety stop */
    KX_EXIT_IO = 4            /* an I/O failure */
};

#endif
