/* A stand-in for Windows' bcryptprimitives.dll under Wine 8, which lacks ProcessPrng (Windows
 * 10 and later have it; Rust's standard library calls it for random hash seeds). Built with
 * mingw into a test prefix's system32 by tests/acceptance/wine_env.py, never shipped. */
#include <windows.h>

BOOLEAN WINAPI SystemFunction036(PVOID buffer, ULONG length); /* RtlGenRandom, advapi32 */

__declspec(dllexport) BOOL WINAPI ProcessPrng(PBYTE data, SIZE_T length) {
    while (length > 0) {
        ULONG chunk = length > 0x10000000 ? 0x10000000 : (ULONG)length;
        if (!SystemFunction036(data, chunk)) {
            return FALSE;
        }
        data += chunk;
        length -= chunk;
    }
    return TRUE;
}
