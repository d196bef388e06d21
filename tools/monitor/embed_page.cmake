# cmake -DINPUT=monitor.html -DOUTPUT=monitor_page.cc -P embed_page.cmake: the page as a C++ raw
# string (tools/monitor/monitor_page.h). The page must not contain the delimiter )dnmpcpage".
file(READ "${INPUT}" content)
string(FIND "${content}" ")dnmpcpage\"" clash)
if(NOT clash EQUAL -1)
  message(FATAL_ERROR "${INPUT} contains the raw-string delimiter )dnmpcpage\"")
endif()
file(WRITE "${OUTPUT}.tmp"
  "// Generated from tools/monitor/web/monitor.html by tools/monitor/embed_page.cmake.\n"
  "#include \"tools/monitor/monitor_page.h\"\n"
  "namespace dnmpc::monitor {\n"
  "const char* const kMonitorPage = R\"dnmpcpage(${content})dnmpcpage\";\n"
  "}  // namespace dnmpc::monitor\n")
file(RENAME "${OUTPUT}.tmp" "${OUTPUT}")
