// Default run-time options of the sanitizers, linked into every executable of a sanitizer
// build (AAGS_SANITIZE, docs/HARDENING.md), so that the tests, the `aags` they run and the
// fuzz harnesses behave the same whether or not ASAN_OPTIONS / UBSAN_OPTIONS are set (the
// variables, when set, are applied after these defaults and win).
//   halt_on_error / abort_on_error: the first report ends the program with SIGABRT, so a
//     test that hits one fails (UBSan is also built with -fno-sanitize-recover=all);
//   detect_leaks: a leak at exit is a report; detect_stack_use_after_return,
//   check_initialization_order, strict_string_checks: the checks ASan leaves off by default.
extern "C" const char* __asan_default_options() {
  return "halt_on_error=1:abort_on_error=1:detect_leaks=1:detect_stack_use_after_return=1:"
         "check_initialization_order=1:strict_string_checks=1";
}
extern "C" const char* __ubsan_default_options() { return "halt_on_error=1:abort_on_error=1:print_stacktrace=1"; }
