/*
** kx_script_control — `control:` values and the interaction schedule (see
** kx_script_control.h).
*/
#include "kx_script_control.h"
#include "kx_yaml.h"
#include "kx_keys.h"
#include "kx_bounds.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char *const mode_names[] = { "position", "free", "impedance", "transparent" };

const char *kx_ctl_mode_name(int mode)
{
    return mode >= 0 && mode < 4 ? mode_names[mode] : "?";
}

void kx_ctl_default(kx_ctl *c)
{
    c->mode = KX_MODE_POSITION;
    c->guidance = kx_keys_find("impedance", "guidance")->def;
    c->stiffness = kx_keys_find("impedance", "stiffness_Nm_rad")->def;
    c->damping = kx_keys_find("impedance", "damping_Nm_s_rad")->def;
}

int kx_ctl_parse(const kx_yaml_node *node, const kx_ctl *prev, kx_ctl *out,
                 char *err, size_t errsz)
{
    kx_ctl c = *prev;
    if (node->kind == KX_YAML_SCALAR) {
        char m[32];
        if (kx_yaml_string(node, NULL, sizeof m - 1, m, sizeof m, err, errsz)) return -1;
        int k;
        for (k = 0; k < 4 && strcmp(m, mode_names[k]); k++)
            ;
        if (k == 4)
            return kx_yaml_error(node, err, errsz, "'%s': expected position, free, "
                                 "transparent, impedance or {impedance: {guidance, "
                                 "stiffness_Nm_rad, damping_Nm_s_rad}}", m);
        c.mode = k;
        if (k == KX_MODE_IMPEDANCE && prev->mode != KX_MODE_IMPEDANCE)
            c.guidance = kx_keys_find("impedance", "guidance")->def;
        *out = c;
        return 0;
    }
    static const char *const top[] = { "impedance", NULL };
    if (node->kind != KX_YAML_MAPPING)
        return kx_yaml_error(node, err, errsz, "expected a mode name or {impedance: {...}}");
    if (kx_yaml_map_check_keys(node, top, NULL, err, errsz)) return -1;
    const kx_yaml_node *imp = kx_yaml_map_find(node, "impedance");
    if (!imp || imp->n == 0) {
        if (imp && imp->kind == KX_YAML_MAPPING) {
            c.mode = KX_MODE_IMPEDANCE;
            if (prev->mode != KX_MODE_IMPEDANCE)
                c.guidance = kx_keys_find("impedance", "guidance")->def;
            *out = c;
            return 0;
        }
        return kx_yaml_error(imp ? imp : node, err, errsz,
                             "expected {impedance: {guidance, stiffness_Nm_rad, "
                             "damping_Nm_s_rad}}");
    }
    if (kx_yaml_expect_mapping(imp, NULL, err, errsz) ||
        kx_yaml_map_check_keys(imp, kx_keys_allowed("impedance"), NULL, err, errsz))
        return -1;
    double g0 = prev->mode == KX_MODE_IMPEDANCE ? prev->guidance
                                                : kx_keys_find("impedance", "guidance")->def;
    if (kx_keys_get_number(imp, "impedance", "guidance", 1, g0, &c.guidance, err, errsz) ||
        kx_keys_get_number(imp, "impedance", "stiffness_Nm_rad", 1, prev->stiffness,
                           &c.stiffness, err, errsz) ||
        kx_keys_get_number(imp, "impedance", "damping_Nm_s_rad", 1, prev->damping,
                           &c.damping, err, errsz))
        return -1;
    c.mode = KX_MODE_IMPEDANCE;
    *out = c;
    return 0;
}
