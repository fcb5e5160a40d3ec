# kvp_knowledge: the PKS-style language, grounded tasks, knowledge states, the contingent
# planner, plan trees and the plan validator (see knowledge/README.md). Standard library + fmt.
add_library(kvp_knowledge
  error.cc
  lexer.cc
  parser.cc
  compile.cc
  compile_check.cc
  compile_init.cc
  compile_ground.cc
  compile_actions.cc
  compile_prune.cc
  task.cc
  state.cc
  semantics.cc
  extern_oracle.cc
  relaxation.cc
  tie_ranks.cc
  role_ranks.cc
  goal_agenda.cc
  planner.cc
  planner_reuse.cc
  planner_reuse_closure.cc
  planner_search.cc
  planner_macros.cc
  planner_and_or.cc
  planner_stages.cc
  plan_shortcut.cc
  plan_tree.cc
  validator.cc
  explain.cc
)
target_link_libraries(kvp_knowledge PUBLIC fmt::fmt)
kvp_warnings(kvp_knowledge)
kvp_expose_headers(kvp_knowledge knowledge)

# kvp-plan, the command-line planner, is built in server/ (it joins the knowledge level, the
# PDDL front end and the geometric oracle).

# libFuzzer target for the language front end, only with -DKVP_FUZZ=ON (knowledge/README.md,
# "Fuzzing"). With clang: -fsanitize=fuzzer. With GCC (clang 14 cannot compile libstdc++ 12's
# <expected>): trace-pc instrumentation fed to libFuzzer's runtime through extra counters.
if(KVP_FUZZ)
  set(kvp_fuzz_sources error.cc lexer.cc parser.cc compile.cc compile_check.cc compile_init.cc
      compile_ground.cc compile_actions.cc compile_prune.cc task.cc state.cc semantics.cc
      extern_oracle.cc fuzz/parser_fuzz.cc)
  if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    add_executable(kvp_knowledge_parser_fuzz fuzz/parser_fuzz.cc)
    target_compile_options(kvp_knowledge_parser_fuzz PRIVATE -fsanitize=fuzzer,address,undefined)
    target_link_options(kvp_knowledge_parser_fuzz PRIVATE -fsanitize=fuzzer,address,undefined)
    target_link_libraries(kvp_knowledge_parser_fuzz PRIVATE kvp_knowledge)
  else()
    file(GLOB kvp_fuzzer_runtime
         /usr/lib/llvm-*/lib/clang/*/lib/linux/libclang_rt.fuzzer-x86_64.a)
    if(kvp_fuzzer_runtime)
      list(GET kvp_fuzzer_runtime 0 kvp_fuzzer_runtime)
      add_library(kvp_fuzz_coverage OBJECT fuzz/gcc_coverage.cc)
      add_executable(kvp_knowledge_parser_fuzz ${kvp_fuzz_sources}
                     $<TARGET_OBJECTS:kvp_fuzz_coverage>)
      target_compile_options(kvp_knowledge_parser_fuzz PRIVATE
                             -fsanitize=address,undefined -fsanitize-coverage=trace-pc)
      target_link_options(kvp_knowledge_parser_fuzz PRIVATE -fsanitize=address,undefined
                          -Wl,--allow-multiple-definition)
      target_include_directories(kvp_knowledge_parser_fuzz PRIVATE
                                 ${PROJECT_BINARY_DIR}/include/knowledge)
      target_link_libraries(kvp_knowledge_parser_fuzz PRIVATE ${kvp_fuzzer_runtime} fmt::fmt
                            Threads::Threads)
    else()
      message(WARNING "KVP_FUZZ: no libclang_rt.fuzzer found, parser fuzz target not built")
    endif()
  endif()
endif()

# The contingent PDDL front end (kvp_pddl) builds on kvp_knowledge.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/pddl/CMakeLists.txt)
  add_subdirectory(pddl)
endif()
