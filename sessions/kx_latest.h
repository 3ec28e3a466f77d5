/*
** kx_latest — DIR/latest, a symlink to the newest run directory in a runs
** folder.  Replaced atomically: a symlink under a unique temporary name in
** DIR (created, never overwritten), then rename() over DIR/latest, so a
** reader sees the old link or the new one, never none.  Whatever scans a
** runs folder skips it (kx_latest_is_link).
*/
#ifndef KX_LATEST_H
#define KX_LATEST_H

#include <stddef.h>

#define KX_LATEST_NAME "latest"

/* Points out_dir/latest at run_dir (a directory directly inside out_dir;
** the link holds its base name).  An existing out_dir/latest that is not a
** symlink is left alone (-1).  Returns 0, or -1 with the reason in err. */
int kx_latest_update(const char *out_dir, const char *run_dir, char *err, size_t errsz);

/* 1 if the entry name of a runs folder is the latest link (skip it). */
int kx_latest_is_link(const char *entry_name);

#endif
