#define _POSIX_C_SOURCE 200809L
#include "kx_signal.h"

#include <string.h>

volatile sig_atomic_t kx_signal_caught = 0;

static void on_signal(int sig)
{
    if (kx_signal_caught) {     /* the second one: the default action */
        signal(sig, SIG_DFL);
        raise(sig);
        return;
    }
    kx_signal_caught = sig;
}

void kx_signal_install(void)
{
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_signal;
    sigemptyset(&sa.sa_mask);
    sa.sa_flags = 0;
    sigaction(SIGINT, &sa, NULL);
    sigaction(SIGTERM, &sa, NULL);
}

int kx_signal_exit_code(void)
{
    return kx_signal_caught ? 128 + (int)kx_signal_caught : 0;
}
