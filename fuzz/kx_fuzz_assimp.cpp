// kx_fuzz_assimp — Debian's assimp 5.2 is built with its internal
// assertions on (ASSIMP_BUILD_DEBUG): a failed ai_assert calls
// Assimp::aiAssertViolation, which prints and aborts the process.  Fuzzed
// mesh files trip them within seconds (for instance an OFF file whose faces
// the triangulation step miscounts), which would stop fuzz_mesh_load from
// ever reaching kneexo's own code.  This definition interposes the library's
// (it is an exported symbol, called through the PLT) and throws instead; the
// importer's exception region turns that into a failed import, which
// kx_mesh_load reports as "not a mesh".  Counted, so a run can tell.
#include <atomic>
#include <stdexcept>
#include <string>

extern "C" { std::atomic<long> kx_fuzz_assimp_asserts{0}; }

namespace Assimp {
void aiAssertViolation(const char *expr, const char *file, int line)
{
    kx_fuzz_assimp_asserts++;
    throw std::runtime_error(std::string("assimp assertion failed: ") + expr + " (" +
                             file + ":" + std::to_string(line) + ")");
}
}
