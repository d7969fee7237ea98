# Writes a C++ source holding the text of each IDL file (run by idl/CMakeLists.txt).
set(body "#include \"idl/idl_texts.hpp\"\n\nnamespace shipauto::idl {\n\nconst std::map<std::string, std::string>& idl_texts() {\n  static const std::map<std::string, std::string> texts{\n")
foreach(type IN LISTS TYPES)
  file(READ ${IDL_DIR}/${type}.idl text)
  string(APPEND body "      {\"shipauto::${type}\", R\"shipauto_idl(${text})shipauto_idl\"},\n")
endforeach()
string(APPEND body "  };\n  return texts;\n}\n\n}  // namespace shipauto::idl\n")
file(WRITE ${OUT} "${body}")
