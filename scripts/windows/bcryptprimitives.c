/* Wine 8 lacks bcryptprimitives.dll, whose ProcessPrng the Rust standard library imports on
 * Windows (Windows 10 and later have it). This stand-in, for the test runs under Wine only
 * (it is never packed into an FMU), fills the buffer from advapi32's RtlGenRandom
 * (SystemFunction036), which Wine has. */
#include <windows.h>

BOOLEAN WINAPI SystemFunction036(PVOID buffer, ULONG length);

BOOL WINAPI ProcessPrng(PBYTE data, SIZE_T length)
{
    while (length > 0) {
        ULONG chunk = length > 0x40000000 ? 0x40000000 : (ULONG)length;
        if (!SystemFunction036(data, chunk))
            return FALSE;
        data += chunk;
        length -= chunk;
    }
    return TRUE;
}
