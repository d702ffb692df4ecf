/* The core's test image on bare metal: CppUTest's static objects register their destructors with
 * __cxa_atexit, which names the image by __dso_handle. crtbegin.o defines it, but the Cortex-M
 * runtime links with -nostartfiles (its own reset code), so the test image defines it here. A
 * flight image has no static destructor and must not have it (tests/checks). */
void* __dso_handle __attribute__((visibility("hidden"))) = &__dso_handle;
