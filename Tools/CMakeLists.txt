# One folder per command-line tool; each returns early when its dependencies are off.
# Common/ is what they share.
add_subdirectory(Common)
foreach(_tool disc-register disc-bench disc-simulate disc-eval disc-report)
  add_subdirectory(${_tool})
endforeach()
