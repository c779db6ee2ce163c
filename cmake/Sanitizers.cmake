# Sanitizer and fuzzing options (issue 12). Included by the top-level CMakeLists.txt before the
# layer libraries are defined, so that every target of the build is instrumented alike.
#
# ACSROUTE_SANITIZE: AddressSanitizer + UndefinedBehaviorSanitizer, every check fatal. With clang
#   also the checks GCC's UBSan does not have (see ACSROUTE_CLANG_UB_CHECKS below).
# ACSROUTE_FUZZ (clang only): instruments every target for libFuzzer (-fsanitize=fuzzer-no-link)
#   and builds the harnesses of fuzz/ (linked with -fsanitize=fuzzer). Combined with
#   ACSROUTE_SANITIZE one build serves the whole test suite and the fuzzers (scripts/test.sh).

# Clang-only UBSan checks, enabled because the code (and the headers of Eigen, nlohmann_json,
# fmt, CLI11 and GoogleTest that it instantiates) is clean under them:
#   float-cast-overflow         a double out of the range of the integer it is converted to (UB)
#   implicit-integer-truncation an implicit integer conversion that loses bits
#   implicit-integer-sign-change an implicit conversion that changes an integer's sign
#   nullability-*, unsigned-integer-overflow, float-divide-by-zero: left out. unsigned overflow
#   is defined behaviour and used on purpose by the hashes of libstdc++ and nlohmann_json;
#   floating division by zero is IEEE-defined and the code relies on inf/NaN propagating into
#   its checks (margins, NaN "not applicable" values).
set(ACSROUTE_CLANG_UB_CHECKS
    float-cast-overflow implicit-integer-truncation implicit-integer-sign-change
    CACHE STRING "Extra UBSan checks used with clang when ACSROUTE_SANITIZE is ON")

# Bit-identical results across compilers (scripts/determinism.sh): no fused multiply-add
# contraction, which clang allows by default within an expression and GCC across expressions
# whenever the target has FMA.
add_compile_options(-ffp-contract=off)

if(ACSROUTE_SANITIZE)
  set(_san address,undefined)
  if(CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    list(JOIN ACSROUTE_CLANG_UB_CHECKS "," _extra)
    if(_extra)
      string(APPEND _san ",${_extra}")
    endif()
  endif()
  # Undefined behaviour is fatal at once. The implicit-conversion checks (not UB, not in the
  # "undefined" group) stay recoverable in the code and are made fatal by the runtime option
  # UBSAN_OPTIONS=halt_on_error=1, which scripts/test.sh and scripts/fuzz.sh set; without it
  # they are reported and the run goes on (useful to list every site at once).
  add_compile_options(-fsanitize=${_san} -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  if(CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    add_compile_options(-fsanitize-ignorelist=${CMAKE_CURRENT_LIST_DIR}/ubsan-ignorelist.txt)
  endif()
  # GCC 12 reports -Wmaybe-uninitialized false positives inside libstdc++'s std::regex when the
  # sanitizers instrument -O1 code (the Release build, which sees the same code, is clean).
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    add_compile_options(-Wno-maybe-uninitialized)
  endif()
  add_link_options(-fsanitize=${_san})
endif()

option(ACSROUTE_FUZZ "Build the libFuzzer harnesses of fuzz/ (clang only)" OFF)
if(ACSROUTE_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "ACSROUTE_FUZZ needs clang (libFuzzer): configure with "
                        "-DCMAKE_CXX_COMPILER=clang++ (Debian packages clang, libclang-rt-14-dev)")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()
