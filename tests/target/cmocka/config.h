/*
 * config.h for cmocka (Debian source package, build/third_party/cmocka/src/cmocka.c) compiled for
 * the cross targets: the Cortex-M3 test images (arm-none-eabi-gcc, newlib with semihosting) and
 * the ARM Linux test programs (arm-linux-gnueabihf-gcc, glibc; the Debian archive has no armhf
 * libcmocka for this cross set-up). It stands in for the config.h that cmocka's CMake run would
 * generate from config.h.cmake. Bare metal: the headers and functions newlib provides, and no
 * signals, no clock and no thread-local storage. Linux: the same plus what glibc has.
 *
 * Signals off: a bare-metal core raises a fault exception, not a signal, so cmocka must not
 * install signal handlers (UNIT_TESTING_DEBUG makes handle_exceptions 0); a fault in a test ends
 * the image through mcu_exception() (fsw/port/mcu/mcu_rt.c) with a failure status instead.
 * <signal.h> is still included because cmocka names SIGFPE and friends in a table.
 */
#ifndef ADCS_CMOCKA_TARGET_CONFIG_H
#define ADCS_CMOCKA_TARGET_CONFIG_H

#define PACKAGE "cmocka"
#define VERSION "1.1.5"

#define HAVE_ASSERT_H 1
#define HAVE_INTTYPES_H 1
#define HAVE_MALLOC_H 1
#define HAVE_MEMORY_H 1
#define HAVE_SETJMP_H 1
#define HAVE_SIGNAL_H 1
#define HAVE_STDARG_H 1
#define HAVE_STDDEF_H 1
#define HAVE_STDINT_H 1
#define HAVE_STDIO_H 1
#define HAVE_STDLIB_H 1
#define HAVE_STRINGS_H 1
#define HAVE_STRING_H 1
#define HAVE_SYS_STAT_H 1
#define HAVE_SYS_TYPES_H 1
#define HAVE_TIME_H 1
#define HAVE_UNISTD_H 1

#define HAVE_CALLOC 1
#define HAVE_EXIT 1
#define HAVE_FPRINTF 1
#define HAVE_SNPRINTF 1
#define HAVE_VSNPRINTF 1
#define HAVE_FREE 1
#define HAVE_LONGJMP 1
#define HAVE_MALLOC 1
#define HAVE_MEMCPY 1
#define HAVE_MEMSET 1
#define HAVE_PRINTF 1
#define HAVE_SETJMP 1
#define HAVE_STRCMP 1
#define HAVE_STRCPY 1

/* Not defined on purpose: HAVE_SIGNAL, HAVE_STRSIGNAL, HAVE_SIGLONGJMP (plain setjmp/longjmp),
 * HAVE_CLOCK_GETTIME, HAVE_CLOCK_REALTIME (no test timing), HAVE_STRUCT_TIMESPEC,
 * HAVE_GCC_THREAD_LOCAL_STORAGE (one thread). */
#ifdef __linux__
#define HAVE_SIGNAL 1
#define HAVE_STRSIGNAL 1
#define HAVE_SIGLONGJMP 1
#define HAVE_CLOCK_GETTIME 1
#define HAVE_CLOCK_REALTIME 1
#define HAVE_STRUCT_TIMESPEC 1
#define HAVE_GCC_THREAD_LOCAL_STORAGE 1
#else
#define UNIT_TESTING_DEBUG 1
#endif

#define WORDS_SIZEOF_VOID_P 4

#endif /* ADCS_CMOCKA_TARGET_CONFIG_H */
