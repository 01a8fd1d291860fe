# Ctrl-C must say the run was interrupted: translate gets SIGINT once its output folder exists
# (the handler is installed before the command line is parsed, the folder is created while it
# is), then must stop its rollout, write whole files, set "interrupted": true in summary.json,
# say so on stderr and exit with code 130 (cli.hpp, interrupt.hpp). POSIX sh and kill.
#
#   cmake -DPROGRAM=<translate> -DOUT=<folder> -P expect_interrupt.cmake
file(REMOVE_RECURSE "${OUT}")
set(script [=[
"$1" --ticks 1000000 --out "$2" >"$2.out" 2>"$2.err" &
pid=$!
n=0
while [ ! -d "$2" ] && [ $n -lt 600 ]; do sleep 0.1; n=$((n+1)); done
sleep 0.5
kill -INT $pid
wait $pid
echo "rc=$?"
]=])
execute_process(COMMAND sh -c "${script}" sh "${PROGRAM}" "${OUT}"
  RESULT_VARIABLE shell OUTPUT_VARIABLE rc TIMEOUT 300)
file(READ "${OUT}.err" err)
file(READ "${OUT}/summary.json" summary)
if(NOT rc MATCHES "rc=130" OR NOT err MATCHES "translate: interrupted \\(Ctrl-C\\)"
   OR NOT summary MATCHES "\"interrupted\": true" OR NOT summary MATCHES "\"status\": \"stopped\"")
  message(FATAL_ERROR "expected exit code 130, the message and \"interrupted\": true, got "
    "'${rc}'\nstderr:\n${err}\nsummary.json:\n${summary}")
endif()
message(STATUS "${rc}: ${err}")
