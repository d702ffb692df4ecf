# Link options of a flight image: every allocator wrapped and no wrapper defined, so a heap use
# anywhere in the image (malloc, new, newlib's _sbrk) is an undefined reference: the build fails.
set(RWTACHO_NO_HEAP_LINK -Wl,--wrap=malloc,--wrap=free,--wrap=calloc,--wrap=realloc,--wrap=_sbrk,--wrap=_malloc_r
    -Wl,--wrap=_free_r,--wrap=_Znwj,--wrap=_Znaj,--wrap=_ZdlPv,--wrap=_ZdaPv,--wrap=_ZdlPvj)
