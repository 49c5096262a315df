/* A test fixture, never shipped: Rust 1.78 and later draw random bytes (HashMap's seeds) through
 * ProcessPrng of bcryptprimitives.dll, which Windows 10 and later have and Debian's Wine 8.0 lacks, so a
 * Rust DLL does not load under that Wine without this stand-in. It forwards to BCryptGenRandom, which Wine
 * has. Built by tests/test_windows.py and tools/bench/wine.sh:
 *   x86_64-w64-mingw32-gcc -shared -o bcryptprimitives.dll bcryptprimitives.c bcryptprimitives.def -lbcrypt */
#include <windows.h>
#include <bcrypt.h>

BOOL WINAPI ProcessPrng(PBYTE data, SIZE_T size) {
    while (size > 0) {
        ULONG chunk = size > 0x40000000 ? 0x40000000 : (ULONG)size;
        if (BCryptGenRandom(NULL, data, chunk, BCRYPT_USE_SYSTEM_PREFERRED_RNG) != 0) return FALSE;
        data += chunk, size -= chunk;
    }
    return TRUE;
}
