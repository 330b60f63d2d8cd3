# Installs playwright-core into DIR/node_modules from DIR/package-lock.json when it is
# missing or older than the lock file (cmake -DDIR=… -DNPM=npm -P npm_ci.cmake).
set(_stamp ${DIR}/node_modules/.package-lock.json)
if(EXISTS ${DIR}/node_modules/playwright-core/package.json AND EXISTS ${_stamp}
   AND NOT ${DIR}/package-lock.json IS_NEWER_THAN ${_stamp})
  message(STATUS "playwright-core already installed in ${DIR}/node_modules")
  return()
endif()
execute_process(COMMAND ${NPM} ci --no-audit --no-fund --loglevel=error
                WORKING_DIRECTORY ${DIR} RESULT_VARIABLE _rc)
if(NOT _rc EQUAL 0)
  message(FATAL_ERROR "npm ci in ${DIR} failed (${_rc}); is npm installed (scripts/install-deps.sh test)?")
endif()
