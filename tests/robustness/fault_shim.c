/* Fault injection for tests/robustness/test_file_safety.cpp (docs/robustness.md "Fault
 * injection"): an LD_PRELOAD library that wraps read(2) and pread(2) for one file, chosen by
 * the environment, and makes it fail the way real devices and concurrent writers do (reads of
 * either kind counted together, from any thread):
 *   ST_FAULT_PATH=/path/of/the/file   the file (as /proc/self/fd/N resolves it)
 *   ST_FAULT=eio     the second read of that file fails with EIO (a bad sector, a dropped
 *                    network mount) after the first returned data;
 *   ST_FAULT=shrink  after the first read of that file returns, the file is truncated to
 *                    half its size (another program rewriting it while we read).
 *   ST_FAULT=no-osmesa  dlopen of libOSMesa fails (a machine without Mesa's off-screen
 *                    library: stereotoon opens it on first render, lib/gl/osmesa_library.h).
 * Nothing else is changed; without the variables the wrappers only forward. */
#define _GNU_SOURCE
#include <dlfcn.h>
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

static ssize_t (*real_read)(int, void*, size_t);
static ssize_t (*real_pread)(int, void*, size_t, off_t);
static ssize_t (*real_pread64)(int, void*, size_t, off_t);
static int reads_of_target;

static int IsTarget(int fd) {
  const char* want = getenv("ST_FAULT_PATH");
  if (!want || !*want) return 0;
  char link[64], path[4096];
  snprintf(link, sizeof link, "/proc/self/fd/%d", fd);
  const ssize_t n = readlink(link, path, sizeof path - 1);
  if (n <= 0) return 0;
  path[n] = 0;
  return strcmp(path, want) == 0;
}

/* One read of the target (offset < 0: read(2)), with the fault applied. */
static ssize_t FaultyRead(int fd, void* buf, size_t count, off_t offset) {
  const char* fault = getenv("ST_FAULT");
  const int nth = __atomic_add_fetch(&reads_of_target, 1, __ATOMIC_SEQ_CST);
  if (fault && strcmp(fault, "eio") == 0 && nth >= 2) {
    errno = EIO;
    return -1;
  }
  const ssize_t got = offset < 0 ? real_read(fd, buf, count) : real_pread(fd, buf, count, offset);
  if (fault && strcmp(fault, "shrink") == 0 && nth == 1) {
    struct stat st;
    if (fstat(fd, &st) == 0) truncate(getenv("ST_FAULT_PATH"), st.st_size / 2);
  }
  return got;
}

ssize_t read(int fd, void* buf, size_t count) {
  if (!real_read) real_read = (ssize_t(*)(int, void*, size_t))dlsym(RTLD_NEXT, "read");
  if (!IsTarget(fd)) return real_read(fd, buf, count);
  return FaultyRead(fd, buf, count, -1);
}

ssize_t pread(int fd, void* buf, size_t count, off_t offset) {
  if (!real_pread) real_pread = (ssize_t(*)(int, void*, size_t, off_t))dlsym(RTLD_NEXT, "pread");
  if (!IsTarget(fd)) return real_pread(fd, buf, count, offset);
  return FaultyRead(fd, buf, count, offset);
}

ssize_t pread64(int fd, void* buf, size_t count, off_t offset) {
  if (!real_pread64)
    real_pread64 = (ssize_t(*)(int, void*, size_t, off_t))dlsym(RTLD_NEXT, "pread64");
  if (!real_pread) real_pread = real_pread64;
  if (!IsTarget(fd)) return real_pread64(fd, buf, count, offset);
  return FaultyRead(fd, buf, count, offset);
}

void* dlopen(const char* file, int mode) {
  static void* (*real_dlopen)(const char*, int);
  if (!real_dlopen) real_dlopen = (void* (*)(const char*, int))dlsym(RTLD_NEXT, "dlopen");
  const char* fault = getenv("ST_FAULT");
  if (file && fault && strcmp(fault, "no-osmesa") == 0 && strstr(file, "libOSMesa")) return NULL;
  return real_dlopen(file, mode);
}
