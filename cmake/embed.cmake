# Writes OUT: a C++ file defining `const std::string& FUNC()` returning the bytes of IN.
file(READ "${IN}" content HEX)
string(REGEX REPLACE "([0-9a-f][0-9a-f])" "0x\\1," bytes "${content}")
file(WRITE "${OUT}" "#include <string>\nnamespace gnbench {\nconst std::string& ${FUNC}() {\n  static const char data[] = {${bytes}};\n  static const std::string s(data, sizeof(data));\n  return s;\n}\n}  // namespace gnbench\n")
