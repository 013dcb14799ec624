# doc_examples: the README's and docs' command and JSON examples, run against this build's
# binaries and a real daemon (doc_examples_test.py says what runs and how a block is skipped).
find_package(Python3 COMPONENTS Interpreter)
if(NOT Python3_Interpreter_FOUND OR NOT TARGET somaplan-daemon OR NOT TARGET somaplan-client)
  message(STATUS "doc_examples: needs python3 and the daemon; not registered")
  return()
endif()
add_test(NAME doc_examples
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/doc_examples_test.py
                 --source ${PROJECT_SOURCE_DIR} --bin ${CMAKE_RUNTIME_OUTPUT_DIRECTORY})
set_tests_properties(doc_examples PROPERTIES TIMEOUT 600 LABELS "docs")
