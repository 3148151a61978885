/* Preloaded by `tools/dev.sh sanitize` only: dlclose() that keeps the library loaded.
 *
 * Qt unloads its platform plugins and Mesa its driver at exit, before LeakSanitizer looks.
 * Memory those libraries still point to from their own globals then looks leaked ("leak of
 * 128 bytes from <unknown module>", libdbus), in every GUI child of the GL tests. With the
 * libraries kept, LeakSanitizer scans their globals like any other and reports real leaks
 * only (measured: the screenshot child's 240-2304 bytes of reports go away). */
int dlclose(void* handle) {
  (void)handle;
  return 0;
}
