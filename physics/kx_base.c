#include "kx_base.h"

const char *const kx_camera_name[KX_NCAM] = { "side", "front", "three-quarter" };
