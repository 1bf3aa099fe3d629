// ThreadSanitizer suppressions built into the test binaries that read and write image
// files: GDAL (pulled in by OpenCV's imgcodecs) takes two of its own mutexes in both
// orders on one thread, which TSan reports as a potential deadlock. Nothing of ours
// is suppressed. Only consulted by a TSan build.
extern "C" const char* __tsan_default_suppressions();
extern "C" const char* __tsan_default_suppressions() {
  return "deadlock:libgdal.so\n";
}
