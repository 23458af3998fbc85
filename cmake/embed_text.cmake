# cmake -DIN=file -DOUT=file.cpp -DNAME=function -P embed_text.cmake
# Writes a C++ source defining std::string_view remesh::report::assets::NAME() that returns the
# bytes of IN, as raw string literals of at most 60000 bytes each (concatenated by the compiler).
file(READ "${IN}" content)
set(delim "rmsh_embed")
string(FIND "${content}" ")${delim}\"" clash)
if(NOT clash EQUAL -1)
  message(FATAL_ERROR "embed_text: ${IN} contains the delimiter )${delim}\"")
endif()
string(LENGTH "${content}" n)
set(body "")
set(pos 0)
while(pos LESS n)
  string(SUBSTRING "${content}" ${pos} 60000 piece)
  string(APPEND body "R\"${delim}(${piece})${delim}\"\n")
  math(EXPR pos "${pos} + 60000")
endwhile()
file(WRITE "${OUT}.tmp"
  "// Generated from ${IN} by cmake/embed_text.cmake; do not edit.\n"
  "#include <string_view>\n"
  "namespace remesh::report::assets {\n"
  "namespace { constexpr char kText[] =\n${body};\n}\n"
  "std::string_view ${NAME}() { return {kText, sizeof kText - 1}; }\n"
  "}  // namespace remesh::report::assets\n")
file(RENAME "${OUT}.tmp" "${OUT}")
