#!/usr/bin/env python3
"""Flight rule: the flight library's object code needs nothing a flight target must not have.

Usage: check_symbols.py [--nm NM] [--allow NAME ...] [--image] LIBRARY.a|OBJECT.o|IMAGE.elf ...

Reads the symbol tables with `nm` (both mangled and demangled) and fails if the code
  * uses the heap           malloc/calloc/realloc/free, operator new/delete (any form);
  * throws or catches       __cxa_throw, __cxa_allocate_exception, __gxx_personality_*,
                            _Unwind_*, __cxa_begin_catch, std::__throw_* helpers;
  * uses RTTI               typeinfo / typeinfo name (_ZTI*, _ZTS*), __dynamic_cast;
  * uses floating point     soft-float helpers (__aeabi_f*, __aeabi_d*, __addsf3, __muldf3,
                            __floatsidf, __fixdfsi, __extendsfdf2, ...) or libm functions;
  * calls the OS or libc    POSIX/stdio/stdlib/time/thread symbols, errno, exit/abort, guard
                            variables of thread-safe statics, atexit registration;
  * needs anything else     every undefined symbol must be defined in the given files or be
                            on the freestanding allowlist (memcpy/memset/memmove/memcmp and the
                            integer-division helpers of 32-bit targets).
With --image the files are linked images (a firmware ELF): everything is defined there, so every
category applies to the defined symbols too (an image that contains malloc, __aeabi_dadd or
__cxa_atexit pulled them in). memcpy and the other freestanding helpers may be defined.
Exit status 0 when clean, 1 on a violation, 2 on a usage error.
"""
import argparse
import re
import subprocess
import sys

CATEGORIES = [
    ("heap", [r"^malloc$", r"^calloc$", r"^realloc$", r"^free$", r"^aligned_alloc$", r"^posix_memalign$",
              r"^memalign$", r"^valloc$", r"^_Zn[wa]", r"^_Zd[la]", r"operator new", r"operator delete"]),
    ("exceptions", [r"^__cxa_throw$", r"^__cxa_allocate_exception$", r"^__cxa_free_exception$",
                    r"^__cxa_begin_catch$", r"^__cxa_end_catch$", r"^__cxa_rethrow$", r"^__gxx_personality",
                    r"^_Unwind_", r"^__cxa_call_unexpected$", r"std::__throw_", r"^_ZSt\d+__throw_",
                    r"^_ZSt9terminatev$", r"std::terminate"]),
    ("rtti", [r"^_ZTI", r"^_ZTS", r"^typeinfo ", r"^__dynamic_cast$", r"__cxxabiv1::", r"^_ZTVN10__cxxabiv1"]),
    ("float", [r"^__aeabi_[fd]", r"^__aeabi_[ui]?l?2[fd]$", r"^__aeabi_[fd]2", r"^__aeabi_cfcmp", r"^__aeabi_cdcmp",
               r"^__(add|sub|mul|div|neg|pow)[sdtxh]f[23]$", r"^__(eq|ne|lt|le|gt|ge|cmp|unord)[sdtxh]f2$",
               r"^__float(un)?[sdt]i[sdtxh]f$", r"^__fix(uns)?[sdtxh]f[sdt]i$", r"^__extend[sdtxh]f[sdtxh]f2$",
               r"^__trunc[sdtxh]f[sdtxh]f2$", r"^__powi[sdtx]f2$", r"^__(mul|div)[sdtx]c3$"]),
    ("libm", [r"^(sqrt|cbrt|hypot|sin|cos|tan|asin|acos|atan|atan2|sinh|cosh|tanh|exp|exp2|expm1|log|log2|log10|"
              r"log1p|pow|fmod|remainder|floor|ceil|round|lround|llround|trunc|rint|lrint|llrint|nearbyint|"
              r"modf|frexp|ldexp|scalbn|fabs|fmin|fmax|fma|erf|erfc|tgamma|lgamma|copysign|nan)[fl]?$",
              r"^__(sqrt|sin|cos|exp|log|pow)[fl]?_finite$"]),
    ("os-libc", [r"^pthread_", r"^sem_", r"^(open|openat|close|read|write|pread|pwrite|lseek|ioctl|fcntl|poll|"
                 r"select|socket|bind|connect|listen|accept|send|recv|sendto|recvfrom|mmap|munmap|mprotect|"
                 r"fork|execve?|waitpid|kill|signal|sigaction|raise|sleep|usleep|nanosleep|clock_nanosleep|"
                 r"clock_gettime|clock_getres|gettimeofday|time|times|getpid|gettid|syscall|sched_yield|getenv|"
                 r"setenv|exit|_exit|_Exit|abort|atexit|at_quick_exit|system|__errno_location|errno|"
                 r"printf|fprintf|sprintf|snprintf|vprintf|vfprintf|vsnprintf|puts|fputs|putchar|fputc|fwrite|"
                 r"fread|fopen|fclose|fflush|perror|strerror|rand|srand|random|qsort|bsearch|atoi|strtol|"
                 r"strtoul|strtod|stdout|stderr|stdin)$",
                 r"^__cxa_guard_(acquire|release|abort)$", r"^__cxa_atexit$", r"^__dso_handle$",
                 r"^__cxa_thread_atexit", r"^__tls_get_addr$", r"^__libc_", r"^_IO_", r"^__stack_chk_fail$",
                 r"^__assert_fail$", r"^__printf_chk$", r"^__fprintf_chk$", r"^__sprintf_chk$", r"^__snprintf_chk$"]),
]

FREESTANDING = {
    "memcpy", "memset", "memmove", "memcmp",
    # integer helpers that 32-bit targets call for 64-bit arithmetic (no float, no OS)
    "__aeabi_uldivmod", "__aeabi_ldivmod", "__aeabi_uidiv", "__aeabi_idiv", "__aeabi_uidivmod", "__aeabi_idivmod",
    "__aeabi_llsl", "__aeabi_llsr", "__aeabi_lasr", "__aeabi_lmul", "__aeabi_memcpy", "__aeabi_memcpy4",
    "__aeabi_memcpy8", "__aeabi_memset", "__aeabi_memset4", "__aeabi_memset8", "__aeabi_memclr",
    "__aeabi_memclr4", "__aeabi_memclr8", "__aeabi_memmove", "__aeabi_memmove4", "__aeabi_memmove8",
    "__udivdi3", "__divdi3", "__umoddi3", "__moddi3", "__udivmoddi4", "__divmoddi4", "__ashldi3", "__lshrdi3",
    "__ashrdi3", "__muldi3", "__clzsi2", "__clzdi2", "__ctzsi2", "__ctzdi2", "__popcountsi2", "__popcountdi2",
    "__udivti3", "__umodti3", "__divti3", "__modti3", "_GLOBAL_OFFSET_TABLE_",
}


def nm(tool, path, demangle, extra):
    args = [tool] + (["-C"] if demangle else []) + extra + [path]
    out = subprocess.run(args, check=True, capture_output=True, text=True).stdout
    syms = []
    for line in out.splitlines():
        line = line.rstrip()
        if not line or line.endswith(":"):
            continue
        m = re.match(r"^\s*(?:[0-9a-fA-F]+\s+)?([A-Za-z?])\s+(.+)$", line)
        if m:
            syms.append((m.group(1), m.group(2)))
    return syms


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--nm", default="nm")
    ap.add_argument("--allow", action="append", default=[])
    ap.add_argument("--image", action="store_true", help="the files are linked images: check defined symbols too")
    ap.add_argument("files", nargs="+")
    a = ap.parse_args()

    problems = []
    defined, undefined = set(), []
    for f in a.files:
        try:
            raw = nm(a.nm, f, False, [])
            dem = nm(a.nm, f, True, [])
        except (OSError, subprocess.CalledProcessError) as e:
            print(f"check_symbols: cannot read {f}: {e}")
            return 2
        for (t, name), (_, pretty) in zip(raw, dem):
            if t in ("U", "w", "v"):
                undefined.append((name, pretty, f))
            else:
                defined.add(name)
                # RTTI or exception tables defined in the flight code itself
                for cat, pats in CATEGORIES:
                    if not a.image and cat not in ("rtti", "exceptions"):
                        continue
                    if name in FREESTANDING:
                        continue
                    if any(re.search(p, name) or re.search(p, pretty) for p in pats):
                        problems.append(f"{cat}: defines {pretty}")

    allow = FREESTANDING | set(a.allow)
    for name, pretty, f in undefined:
        if name in defined:
            continue
        hit = None
        for cat, pats in CATEGORIES:
            if any(re.search(p, name) or re.search(p, pretty) for p in pats):
                hit = cat
                break
        if hit:
            problems.append(f"{hit}: needs {pretty}")
        elif name not in allow:
            problems.append(f"unknown external dependency: needs {pretty} (not freestanding; allowlist it if it is)")

    for p in sorted(set(problems)):
        print(f"FLIGHT RULE VIOLATED: {p}")
    if problems:
        return 1
    n_undef = len({n for n, _, _ in undefined if n not in defined})
    print(f"check_symbols: OK: {len(defined)} defined symbols, {n_undef} external references, all freestanding")
    return 0


if __name__ == "__main__":
    sys.exit(main())
