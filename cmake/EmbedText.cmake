# Turns a text file into a C++ source defining `std::string_view aags::detail::<NAME>()`.
# Usage: cmake -DINPUT=file.csv -DOUTPUT=file.cpp [-DNAME=function] -P EmbedText.cmake
# (NAME defaults to calibrated_confidence_csv, the first embedded file).
if(NOT DEFINED NAME)
  set(NAME calibrated_confidence_csv)
endif()
file(READ "${INPUT}" CONTENT)
# A raw string literal cannot contain its own delimiter.
string(FIND "${CONTENT}" ")aags_table\"" BAD)
if(NOT BAD EQUAL -1)
  message(FATAL_ERROR "${INPUT} contains the raw-string delimiter")
endif()
file(WRITE "${OUTPUT}" "// Generated from ${INPUT} by cmake/EmbedText.cmake. Do not edit.\n#include <string_view>\nnamespace aags::detail {\nstd::string_view ${NAME}() {\n  static constexpr char text[] = R\"aags_table(${CONTENT})aags_table\";\n  return {text, sizeof(text) - 1};\n}\n}  // namespace aags::detail\n")
